"""Per-child personalisation of the pose recogniser (issue 5).

A therapist records a child's own skeletons for each pose (:mod:`.samples`), trains a
classifier for that child from them, starting from the shipped one (:mod:`.training`),
stores and activates it (:mod:`.models`); while that child's session plays, the camera
pipeline recognises with it (:mod:`.switch`). Only skeletons are kept, never images.
"""
