# Jack be nimble: jumping over the candlestick.
# Chanted by text-to-speech; each line shows its pose's pictogram.
title: Jack be nimble
language: en
source: >-
  Traditional English nursery rhyme, anonymous, recorded since about 1800; public domain.
  Adapted for the game: "Jack be nimble, Jack be quick, Jack jump over the candlestick"
  kept, the lines changed or added to name their gesture (jumping jacks, marching, a bow,
  a wave).
intro: "Hello {name}! Shall we jump with Jack? Watch me."
outro: "All done, {name}. Thank you, you jumped so well! Goodbye!"
lines:
  - words: Jack be nimble, jumping jacks
    pose: jumping_jacks
  - words: Jack be quick, march on the spot
    pose: march
  - words: Jack jump over the candlestick
    pose: jump
  - words: Jack takes a bow
    pose: bow
  - words: Bye-bye, Jack!
    pose: wave
