# The Grand Old Duke of York: marching up the hill and down again.
# Chanted by text-to-speech; each line shows its pose's pictogram.
title: The Grand Old Duke of York
language: en
source: >-
  Traditional English nursery rhyme, anonymous (Roud 742): an older form printed in 1642
  ("Old Tarlton's song"), the modern words in Arthur Rackham's Mother Goose (1913); public
  domain. Adapted for the game: one action a line ("he marched them up to the top of the
  hill" as climbing, "halfway up" as the arms out in front).
intro: "Hello {name}! Shall we march with the Grand Old Duke of York? Watch me."
outro: "All done, {name}. Thank you, you marched so well! Goodbye!"
lines:
  - words: Oh, the grand old Duke of York
    pose: hands_on_hips
  - words: He marched his men along
    pose: march
  - words: Up, up, to the top of the hill
    pose: climb
  - words: When they were up, they were up
    pose: hands_up
  - words: When they were down, they were down
    pose: touch_toes
  - words: Halfway up, neither up nor down
    pose: arms_forward
