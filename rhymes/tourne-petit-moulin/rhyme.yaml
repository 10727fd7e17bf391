# Tourne, tourne, petit moulin: the mill, the hands, the bird and the fish.
# Chanted by text-to-speech; each line shows its pose's pictogram.
title: Tourne, tourne, petit moulin
language: fr
source: >-
  Traditional French finger-play comptine of nursery schools, anonymous (no known author),
  passed on orally; public domain as a traditional text. Adapted for the game: the first
  verse as usually sung, and a last line added for the arms crossed.
intro: "Bonjour {name} ! On chante Petit moulin ensemble ? Regarde-moi bien."
outro: "C'est fini, {name}. Merci, tu as super bien joué ! Au revoir !"
lines:
  - words: Tourne, tourne, petit moulin
    pose: rolling_hands
  - words: Tapent, tapent, petites mains
    pose: clap
  - words: Vole, vole, petit oiseau
    pose: flap
  - words: Nage, nage, poisson dans l'eau
    pose: swim
  - words: Le moulin s'arrête, bras croisés
    pose: arms_crossed
