"""Camera sources: one folder per kind (its config class beside its code), joined by
registry.py into the settings' ``camera`` union; base.py says what a source is.

``sim-child`` and ``replay`` give skeletons; ``webcam``, ``file``, ``url`` (OpenCV),
``browser`` (a page's camera) and ``naoqi`` (Pepper's head camera) give frames for the pose
estimator. docs/backends.md says how to add a kind.
"""
