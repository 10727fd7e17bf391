# Mains en l'air: the rhyme of the original study, one gesture per line.
# No recording of the song ships: lines without `audio` are chanted by text-to-speech.
# To use a recording, put it in this folder and either give each line its own file
#   audio: {file: ligne1.ogg}
# or set `song: chanson.ogg` here and give each line where it starts and ends in the song
#   audio: {start: 0.0, end: 3.2}
# `picture` (a file in this folder) replaces the pose's pictogram; `gesture` replaces its
# gesture (same format as rhymes/poses.yaml).
title: Mains en l'air
language: fr
source: "The project's own text, written for the game (the rhyme of the original study): no third-party rights."
intro: "Bonjour {name} ! On chante Mains en l'air ensemble ? Regarde-moi bien."
outro: "C'est fini, {name}. Merci, tu as super bien joué ! Au revoir !"
lines:
  - words: Mains en l'air
    pose: hands_up
  - words: Sur la tête
    pose: hands_on_head
  - words: Aux épaules
    pose: hands_on_shoulders
  - words: Et en avant
    pose: arms_forward
  - words: Bras croisés
    pose: arms_crossed
  - words: Sur les côtés
    pose: hands_on_hips
  - words: Moulinet
    pose: rolling_hands
  - words: Et on se tait
    pose: finger_on_lips
