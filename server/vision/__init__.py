"""What the camera sees, in the order the data flows through it (server/vision/pipeline.py
runs them on a thread of its own, to the event loop):

1. ``cameras/``: sources of frames or skeletons, one folder per kind.
2. ``estimation/``: the pose estimators (BlazePose, top-down ONNX models) turning a frame
   into every person in view, each followed with a stable id and smoothed.
3. ``child/``: which person is the session's child, and whether a newcomer may be them.
4. ``recognition/``: which pose or movement the child holds, how close to the target,
   and the classifier's training and evaluation.

``synthetic/`` draws skeletons for training and for the simulated child; ``skeleton``,
``observation`` and ``openpose_json`` are the types and the file format all rooms share.
"""
