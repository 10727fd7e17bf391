# Pat-a-cake: baking a cake for baby and me.
# Chanted by text-to-speech; each line shows its pose's pictogram.
title: Pat-a-cake
language: en
source: >-
  Traditional English nursery rhyme, anonymous; first printed in Thomas D'Urfey's play
  The Campaigners (1698); public domain. Adapted for the game: "Pat-a-cake, pat-a-cake,
  baker's man", "roll it and pat it" and "put it in the oven for baby and me" kept, lines
  changed or added to name their gesture (come here, knock, a hug).
intro: "Hello {name}! Shall we bake a cake together? Watch me."
outro: "The cake is ready, {name}. Thank you, you played so well! Goodbye!"
lines:
  - words: Pat-a-cake, pat-a-cake, baker's man
    pose: clap
  - words: Come here, baker, bake me a cake
    pose: beckon
  - words: Roll it, roll it
    pose: rolling_hands
  - words: Knock, knock on the oven door
    pose: knock
  - words: Put it in the oven
    pose: arms_forward
  - words: For baby and me
    pose: arms_crossed
