# Savez-vous planter les choux: planting the cabbages with the whole body.
# Chanted by text-to-speech; each line shows its pose's pictogram.
title: Savez-vous planter les choux
language: fr
source: >-
  Traditional French children's round (ronde), anonymous, sung since at least the 19th
  century; public domain. Adapted for the game: the refrain "Savez-vous planter les choux,
  à la mode de chez nous" kept, the verses ("on les plante avec le pied...") rewritten so
  each line says its gesture.
intro: "Bonjour {name} ! On plante les choux ensemble ? Regarde-moi bien."
outro: "Les choux sont plantés, {name}. Merci, tu as super bien joué ! Au revoir !"
lines:
  - words: Savez-vous planter les choux ?
    pose: hands_on_hips
  - words: À la mode de chez nous
    pose: clap
  - words: On se penche, on plante tout en bas
    pose: touch_toes
  - words: On marche avec les pieds
    pose: march
  - words: Et les choux poussent jusqu'en haut
    pose: hands_up
