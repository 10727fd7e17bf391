"""The pose library: gestures, poses and rhymes, loaded and validated (docs/poses.md).

One home for everything about a pose, below the robot and vision, which import from it
(docs/design.md): ``files`` (reading the YAML files, naming their errors), ``gestures``
(the robot's keyframes), ``targets`` (the vocabulary of a pose's target), ``poses`` (one
entry per pose and the coaching phrases), ``rhymes`` (one rhyme folder), ``loading`` (the
whole library together), ``shipped`` (the shipped poses' facts, for vision).
"""
