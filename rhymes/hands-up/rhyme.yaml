# Hands up high: an English rhyme on the eight gestures of "Mains en l'air".
# No recording ships: lines without `audio` are chanted by text-to-speech
# (see rhymes/mains-en-lair/rhyme.yaml for the audio and picture fields).
title: Hands up high
language: en
source: "The project's own text: an English rhyme written for the game on the eight gestures of Mains en l'air; no third-party rights."
intro: "Hello {name}! Shall we play Hands up high together? Watch me."
outro: "All done, {name}. Thank you, you played so well! Goodbye!"
lines:
  - words: Hands up high
    pose: hands_up
  - words: Hands on your head
    pose: hands_on_head
  - words: On your shoulders
    pose: hands_on_shoulders
  - words: Arms out in front
    pose: arms_forward
  - words: Cross your arms
    pose: arms_crossed
  - words: Hands on your hips
    pose: hands_on_hips
  - words: Roll your hands around
    pose: rolling_hands
  - words: And quiet now, shh
    pose: finger_on_lips
