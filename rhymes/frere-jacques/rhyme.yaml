# Frère Jacques: knocking at the door to wake him up.
# Chanted by text-to-speech; each line shows its pose's pictogram.
title: Frère Jacques
language: fr
source: >-
  Traditional French round, anonymous, 18th century (printed from about 1780); public
  domain. Adapted for the game: the first lines kept, "Sonnez les matines, ding, dang,
  dong" and added lines made into sleeping, knocking, clapping and stretching.
intro: "Bonjour {name} ! On réveille Frère Jacques ? Regarde-moi bien."
outro: "Frère Jacques est réveillé, {name}. Merci, tu as super bien joué ! Au revoir !"
lines:
  - words: Frère Jacques, viens ici
    pose: beckon
  - words: Dormez-vous ? Chut !
    pose: finger_on_lips
  - words: Les mains sur la tête, il dort
    pose: hands_on_head
  - words: Toc, toc, toc, à la porte
    pose: knock
  - words: Ding, dang, dong, on tape des mains
    pose: clap
  - words: Réveille-toi, les bras en l'air
    pose: hands_up
