"""Pose estimation: takes a camera frame, gives every person in view as a COCO-18 skeleton
with a stable id (``Person``), smoothed. The interface and its configs are ``estimator``,
the factory ``estimators``; BlazePose and generic top-down ONNX models are the backends.
"""
