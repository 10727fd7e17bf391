# Ainsi font, font, font: the marionettes turn their hands, jump, bow and go.
# Chanted by text-to-speech; each line shows its pose's pictogram
# (see rhymes/mains-en-lair/rhyme.yaml for the audio and picture fields).
title: Ainsi font, font, font
language: fr
source: >-
  Traditional French nursery rhyme (comptine), anonymous, sung since at least the 19th
  century; public domain. Adapted for the game:
  the first couplet and the traditional "Les mains aux côtés, sautez, sautez", with lines
  changed to name their gesture (the hands up, the goodbye wave, the bow).
intro: "Bonjour {name} ! On joue aux petites marionnettes ? Regarde-moi bien."
outro: "Les marionnettes s'en vont, {name}. Bravo, tu as super bien joué ! Au revoir !"
lines:
  - words: Ainsi font, font, font
    pose: rolling_hands
  - words: Les petites marionnettes lèvent les mains
    pose: hands_up
  - words: Les mains aux côtés
    pose: hands_on_hips
  - words: Sautez, sautez, marionnettes
    pose: jump
  - words: Une révérence
    pose: bow
  - words: Et puis s'en vont, coucou !
    pose: wave
