# Head, Shoulders, Knees and Toes: the parts of the body, top to bottom.
# Chanted by text-to-speech; each line shows its pose's pictogram.
title: Head, Shoulders, Knees and Toes
language: en
source: >-
  Traditional English action song, anonymous (no known author), documented as early as
  1912 (The Children's Friend, September 1912) and sung to the tune of "There Is a Tavern
  in the Town" (printed in 1883); public domain as a traditional text. Adapted for the game: one part of the body a line,
  "eyes and ears and mouth and nose" made into a finger on the lips, a last line added.
intro: "Hello {name}! Shall we sing Head, Shoulders, Knees and Toes? Watch me."
outro: "All done, {name}. Thank you, you played so well! Goodbye!"
lines:
  - words: Head
    pose: hands_on_head
  - words: Shoulders
    pose: hands_on_shoulders
  - words: Knees and toes, knees and toes
    pose: touch_toes
  - words: Eyes and ears and mouth, shh
    pose: finger_on_lips
  - words: And reach up high
    pose: hands_up
