# The pose library: every pose a rhyme line may ask for.
#
# Each pose has its labels (one per language), the robot's gesture and how the game judges it:
#   definition: what counts as the pose, in plain words (what a therapist would accept). The
#     synthetic generator draws the pose's variants from it (its `generator`, which holds the
#     definition as a test too), the model card quotes it.
#     A new static pose: this entry, its generator, one build command (docs/poses.md).
#   kind: static (held still) or movement (a repeated motion, e.g. rolling hands)
#   mirror_ok: whether the mirror image counts (a child facing the robot often mirrors it)
#   generator: which generator draws its synthetic samples: a static pose's entry of that name
#     in GENERATORS (server/vision/synthetic/generators.py: the arms, the definition as a
#     test), a movement's recogniser (server/vision/recognition/movement.py)
#   near_body (static poses): whether both wrists stay near the body, in depth (within about
#     0.8 shoulder widths in front of their shoulders); BlazePose's depth rules such a pose
#     out when both wrists are clearly further forward (server/vision/recognition/evidence.py)
#   evidence (optional): what BlazePose's extra points must show when the pose is made:
#     index_at_lips (an index tip at the mouth), hands_at_shoulders (each hand at its own
#     shoulder), wrists_forward (both wrists well in front of the shoulders); skeletons
#     without those points (OpenPose files, Kinect) are judged without it
#   gesture: Pepper joint keyframes, radians, times in seconds from the start of the gesture.
#     Every keyframe names the same joints; the motion starts from the neutral posture
#     (server/robot/joints.py) and must stay within Pepper's joint limits and the speed cap.
#     Joint conventions (NAOqi): ShoulderPitch 0 = arm forward, +1.57 down, -1.57 up;
#     LShoulderRoll > 0 and RShoulderRoll < 0 open the arms; LElbowRoll < 0 and
#     RElbowRoll > 0 bend the elbows; Hand 0 closed, 1 open.
#   target: how close a child came is scored against it (server/vision/recognition/similarity.py), in
#     the definition's terms, per arm in the child's own left/right: shoulder (the upper arm
#     from the torso, degrees: 0 down along the body, 90 level, 180 straight up), elbow (the
#     bend, degrees: 0 straight), reach (shoulder to wrist as the camera sees it, in shoulder
#     widths: arms pointing at the camera look short), across (the wrist past the midline
#     toward the other side, shoulder widths, negative on its own side). Forms: arms (both
#     alike), right/left, either + other (one arm, either one), or hz (a movement's speed,
#     turns per second).
#     The ranges follow the definition: 80 % or more of the generator's samples of a pose
#     (every viewpoint) score 0.8 or more against its target (tests/vision/test_similarity.py).
#   figure (optional): joint angles for the child's pictogram when the robot cannot show the
#     pose exactly (scripts/make_pictograms.py); `finger: L|R` draws a pointing finger.
# Run `comptine rhymes validate` after an edit, then `python scripts/build_classifier.py`
# (`--check`: the check and the pictograms only, in seconds).

# What the robot says to coach the part furthest off (the fix keys of
# server/vision/recognition/similarity.py, in the child's own left/right), in every language.
fixes:
  right_arm_higher: {fr: "Lève le bras droit plus haut !", en: "Raise your right arm higher!"}
  left_arm_higher: {fr: "Lève le bras gauche plus haut !", en: "Raise your left arm higher!"}
  arms_higher: {fr: "Lève les bras plus haut !", en: "Raise your arms higher!"}
  right_arm_lower: {fr: "Baisse un peu le bras droit !", en: "Bring your right arm down a little!"}
  left_arm_lower: {fr: "Baisse un peu le bras gauche !", en: "Bring your left arm down a little!"}
  arms_lower: {fr: "Baisse un peu les bras !", en: "Bring your arms down a little!"}
  right_elbow_bend: {fr: "Plie le coude droit !", en: "Bend your right elbow!"}
  left_elbow_bend: {fr: "Plie le coude gauche !", en: "Bend your left elbow!"}
  elbows_bend: {fr: "Plie les coudes !", en: "Bend your elbows!"}
  right_elbow_straighten: {fr: "Tends bien le bras droit !", en: "Straighten your right arm!"}
  left_elbow_straighten: {fr: "Tends bien le bras gauche !", en: "Straighten your left arm!"}
  elbows_straighten: {fr: "Tends bien les bras !", en: "Straighten your arms!"}
  right_arm_stretch: {fr: "Allonge le bras droit !", en: "Reach out with your right arm!"}
  left_arm_stretch: {fr: "Allonge le bras gauche !", en: "Reach out with your left arm!"}
  arms_stretch: {fr: "Allonge les bras !", en: "Reach out with your arms!"}
  right_arm_forward_more: {fr: "Mets le bras droit bien devant toi !", en: "Point your right arm straight at me!"}
  left_arm_forward_more: {fr: "Mets le bras gauche bien devant toi !", en: "Point your left arm straight at me!"}
  arms_forward_more: {fr: "Mets les bras bien devant toi !", en: "Point your arms straight at me!"}
  right_arm_across: {fr: "Passe la main droite de l'autre côté !", en: "Bring your right hand across to the other side!"}
  left_arm_across: {fr: "Passe la main gauche de l'autre côté !", en: "Bring your left hand across to the other side!"}
  arms_across: {fr: "Croise bien les bras !", en: "Cross your arms!"}
  right_arm_out: {fr: "Mets la main droite sur le côté !", en: "Put your right hand on your side!"}
  left_arm_out: {fr: "Mets la main gauche sur le côté !", en: "Put your left hand on your side!"}
  arms_out: {fr: "Mets les mains sur les côtés !", en: "Put your hands on your sides!"}
  roll_faster: {fr: "Tourne les mains plus vite !", en: "Roll your hands faster!"}
  roll_slower: {fr: "Tourne les mains plus doucement !", en: "Roll your hands more slowly!"}
  roll_steady: {fr: "Tourne les mains sans t'arrêter !", en: "Keep your hands rolling!"}
  roll_round: {fr: "Fais tourner les mains l'une autour de l'autre !", en: "Roll your hands around each other!"}
  move_more: {fr: "Encore, continue !", en: "Again, keep going!"}
  move_bigger: {fr: "Plus grand, comme moi !", en: "Bigger, like me!"}
  move_like_me: {fr: "Regarde-moi et fais pareil !", en: "Watch me and do the same!"}

poses:
  hands_up:
    labels: {fr: "Mains en l'air", en: "Hands up"}
    definition: "Both hands raised high: each wrist above the brow and each elbow above its shoulder, the arms straight up or open in a V or a Y (up to about 60 degrees from vertical), elbows straight or a little bent."
    target: {arms: {shoulder: [130, 180], elbow: [0, 35]}}
    kind: static
    mirror_ok: true
    generator: hands_up
    near_body: true
    gesture:
      keyframes:
        - {t: 1.6, angles: {LShoulderPitch: -1.5, LShoulderRoll: 0.2, LElbowYaw: -1.2, LElbowRoll: -0.05, LWristYaw: 0, LHand: 1.0, RShoulderPitch: -1.5, RShoulderRoll: -0.2, RElbowYaw: 1.2, RElbowRoll: 0.05, RWristYaw: 0, RHand: 1.0}}
  hands_on_head:
    labels: {fr: "Sur la tête", en: "Hands on head"}
    definition: "Both hands on the head, on top or on its sides above the ears, the elbows bent and out to the sides or forward."
    target: {arms: {shoulder: [120, 180], elbow: [60, 130]}}
    kind: static
    mirror_ok: true
    generator: hands_on_head
    near_body: true
    gesture:
      keyframes:
        - {t: 1.6, angles: {LShoulderPitch: -1.537, LShoulderRoll: 0.491, LElbowYaw: 0.083, LElbowRoll: -1.315, LWristYaw: 0, LHand: 0.6, RShoulderPitch: -1.537, RShoulderRoll: -0.491, RElbowYaw: -0.083, RElbowRoll: 1.315, RWristYaw: 0, RHand: 0.6}}
    figure:
      # Hands flat on top of the head, above the face, so the picture reads clearly.
      angles: {LShoulderPitch: -1.547, LShoulderRoll: 0.36, LElbowYaw: 0.055, LElbowRoll: -0.978, RShoulderPitch: -1.547, RShoulderRoll: -0.36, RElbowYaw: -0.055, RElbowRoll: 0.978}
  hands_on_shoulders:
    labels: {fr: "Aux épaules", en: "Hands on shoulders"}
    definition: "Each hand on its own shoulder (or the top of the upper arm), the elbow bent and pointing down, out or a little forward, never raised."
    target: {arms: {shoulder: [0, 60], elbow: [135, 180], reach: [0, 0.6]}}
    kind: static
    mirror_ok: true
    generator: hands_on_shoulders
    near_body: true
    evidence: hands_at_shoulders
    gesture:
      keyframes:
        - {t: 1.5, angles: {LShoulderPitch: -0.403, LShoulderRoll: 1.121, LElbowYaw: -0.714, LElbowRoll: -1.55, LWristYaw: 0, LHand: 0.6, RShoulderPitch: -0.403, RShoulderRoll: -1.121, RElbowYaw: 0.714, RElbowRoll: 1.55, RWristYaw: 0, RHand: 0.6}}
    figure:
      # Pepper's elbows bend only 90 degrees: its hands stop above the shoulders. The
      # child's picture shows the real pose.
      angles: {LShoulderPitch: 1.106, LShoulderRoll: 1.305, LElbowYaw: -2.086, LElbowRoll: -2.6, RShoulderPitch: 1.106, RShoulderRoll: -1.305, RElbowYaw: 2.086, RElbowRoll: 2.6}
  arms_forward:
    labels: {fr: "Bras en avant", en: "Arms forward"}
    definition: "Both arms stretched forward toward the robot, within about 35 degrees of level and of straight ahead, elbows straight or a little bent (the elbows may point a little out), the hands apart or together; seen from the front the arms look short. Arms rounded as in a hug, elbows well out, do not count."
    target: {arms: {shoulder: [20, 165], elbow: [0, 90], reach: [0, 1.3]}}
    kind: static
    mirror_ok: true
    generator: arms_forward
    near_body: false
    evidence: wrists_forward
    gesture:
      keyframes:
        - {t: 1.2, angles: {LShoulderPitch: 0.0, LShoulderRoll: 0.05, LElbowYaw: -1.5, LElbowRoll: -0.02, LWristYaw: 0, LHand: 1.0, RShoulderPitch: 0.0, RShoulderRoll: -0.05, RElbowYaw: 1.5, RElbowRoll: 0.02, RWristYaw: 0, RHand: 1.0}}
    figure:
      # Seen from the front, arms pointing at the child are two discs: draw them from the
      # side, reaching out (the pictogram adds an arrow past the hands).
      turn: 1.2
  arms_crossed:
    labels: {fr: "Bras croisés", en: "Arms crossed"}
    definition: "The forearms crossed in front of the trunk, each hand on the other side of the body (holding the other arm, tucked under it or over the belly), high or low; the hands may be hidden."
    target: {arms: {shoulder: [0, 55], elbow: [20, 135], across: [0.0, 1.5]}}
    kind: static
    mirror_ok: true
    generator: arms_crossed
    near_body: true
    gesture:
      keyframes:
        - {t: 1.4, angles: {LShoulderPitch: 0.747, LShoulderRoll: 0.01, LElbowYaw: -0.17, LElbowRoll: -1.55, LWristYaw: 0, LHand: 0.3, RShoulderPitch: 0.872, RShoulderRoll: -0.01, RElbowYaw: 0.108, RElbowRoll: 1.377, RWristYaw: 0, RHand: 0.3}}
  hands_on_hips:
    labels: {fr: "Sur les côtés", en: "Hands on hips"}
    definition: "Both hands at the sides of the waist or hips (between the lowest ribs and the top of the thighs), the elbows bent out to the side, back or forward; upright, leaning or twisting."
    target: {arms: {shoulder: [20, 80], elbow: [40, 130], across: [-1.2, -0.25]}}
    kind: static
    mirror_ok: true
    generator: hands_on_hips
    near_body: true
    gesture:
      keyframes:
        - {t: 1.2, angles: {LShoulderPitch: 1.56, LShoulderRoll: 0.535, LElbowYaw: -0.083, LElbowRoll: -0.996, LWristYaw: 0, LHand: 0.3, RShoulderPitch: 1.56, RShoulderRoll: -0.535, RElbowYaw: 0.083, RElbowRoll: 0.996, RWristYaw: 0, RHand: 0.3}}
  rolling_hands:
    labels: {fr: "Moulinet", en: "Rolling hands"}
    definition: "The forearms in front of the chest, the hands circling around each other (the moulinet) for about a second or more; drumming, clapping or waving do not count."
    target: {hz: [0.7, 2.5]}
    kind: movement
    mirror_ok: true
    generator: rolling_hands
    gesture:
      keyframes:
        - {t: 1.0, angles: {LShoulderPitch: 0.759, LShoulderRoll: 0.255, LElbowYaw: -0.672, LElbowRoll: -1.55, LWristYaw: 0, LHand: 0.6, RShoulderPitch: 0.886, RShoulderRoll: -0.227, RElbowYaw: 0.344, RElbowRoll: 1.114, RWristYaw: 0, RHand: 0.6}}
        - {t: 1.4, angles: {LShoulderPitch: 0.886, LShoulderRoll: 0.227, LElbowYaw: -0.344, LElbowRoll: -1.114, LWristYaw: 0, LHand: 0.6, RShoulderPitch: 0.759, RShoulderRoll: -0.255, RElbowYaw: 0.672, RElbowRoll: 1.55, RWristYaw: 0, RHand: 0.6}}
        - {t: 1.8, angles: {LShoulderPitch: 0.759, LShoulderRoll: 0.255, LElbowYaw: -0.672, LElbowRoll: -1.55, LWristYaw: 0, LHand: 0.6, RShoulderPitch: 0.886, RShoulderRoll: -0.227, RElbowYaw: 0.344, RElbowRoll: 1.114, RWristYaw: 0, RHand: 0.6}}
        - {t: 2.2, angles: {LShoulderPitch: 0.886, LShoulderRoll: 0.227, LElbowYaw: -0.344, LElbowRoll: -1.114, LWristYaw: 0, LHand: 0.6, RShoulderPitch: 0.759, RShoulderRoll: -0.255, RElbowYaw: 0.672, RElbowRoll: 1.55, RWristYaw: 0, RHand: 0.6}}
        - {t: 2.6, angles: {LShoulderPitch: 0.759, LShoulderRoll: 0.255, LElbowYaw: -0.672, LElbowRoll: -1.55, LWristYaw: 0, LHand: 0.6, RShoulderPitch: 0.886, RShoulderRoll: -0.227, RElbowYaw: 0.344, RElbowRoll: 1.114, RWristYaw: 0, RHand: 0.6}}
        - {t: 3.0, angles: {LShoulderPitch: 0.886, LShoulderRoll: 0.227, LElbowYaw: -0.344, LElbowRoll: -1.114, LWristYaw: 0, LHand: 0.6, RShoulderPitch: 0.759, RShoulderRoll: -0.255, RElbowYaw: 0.672, RElbowRoll: 1.55, RWristYaw: 0, RHand: 0.6}}
        - {t: 3.4, angles: {LShoulderPitch: 0.759, LShoulderRoll: 0.255, LElbowYaw: -0.672, LElbowRoll: -1.55, LWristYaw: 0, LHand: 0.6, RShoulderPitch: 0.886, RShoulderRoll: -0.227, RElbowYaw: 0.344, RElbowRoll: 1.114, RWristYaw: 0, RHand: 0.6}}
  finger_on_lips:
    labels: {fr: "Chut", en: "Finger on lips"}
    definition: "One index finger on the lips, either hand: the wrist just under or beside the mouth, the other arm down or at rest."
    target: {either: {shoulder: [0, 50], elbow: [115, 180], reach: [0, 0.8]}, other: {shoulder: [0, 45]}}
    kind: static
    mirror_ok: true
    generator: finger_on_lips
    near_body: true
    evidence: index_at_lips
    gesture:
      keyframes:
        - {t: 1.4, angles: {LShoulderPitch: 1.55, LShoulderRoll: 0.12, LElbowYaw: -1.2, LElbowRoll: -0.5, LWristYaw: 0.0, LHand: 0.3, RShoulderPitch: -0.15, RShoulderRoll: -0.01, RElbowYaw: 0.711, RElbowRoll: 1.55, RWristYaw: 0, RHand: 0.0}}
    figure:
      # The fist under the chin, the finger up on the lips.
      angles: {RShoulderPitch: 1.199, RShoulderRoll: -0.077, RElbowYaw: 0.654, RElbowRoll: 2.378}
      finger: R
  wave:
    labels: {fr: "Coucou", en: "Wave"}
    definition: "One hand raised (the wrist above the elbow, at shoulder height or higher) swings from side to side, left-right-left at least (three sweeps), either hand or both; a hand held up still, moved once, or rapped back and forth in small quick raps (a knock) does not count."
    kind: movement
    mirror_ok: true
    generator: wave
    gesture:
      keyframes:
        - {t: 1.2, angles: {LShoulderPitch: 1.55, LShoulderRoll: 0.12, LElbowYaw: -1.2, LElbowRoll: -0.5, LWristYaw: 0.0, LHand: 0.3, RShoulderPitch: -0.9, RShoulderRoll: -0.35, RElbowYaw: 1.6, RElbowRoll: 1.0, RWristYaw: -0.0, RHand: 1.0}}
        - {t: 1.55, angles: {LShoulderPitch: 1.55, LShoulderRoll: 0.12, LElbowYaw: -1.2, LElbowRoll: -0.5, LWristYaw: 0.0, LHand: 0.3, RShoulderPitch: -0.9, RShoulderRoll: -0.75, RElbowYaw: 1.6, RElbowRoll: 0.6, RWristYaw: -0.0, RHand: 1.0}}
        - {t: 1.9, angles: {LShoulderPitch: 1.55, LShoulderRoll: 0.12, LElbowYaw: -1.2, LElbowRoll: -0.5, LWristYaw: 0.0, LHand: 0.3, RShoulderPitch: -0.9, RShoulderRoll: -0.35, RElbowYaw: 1.6, RElbowRoll: 1.0, RWristYaw: -0.0, RHand: 1.0}}
        - {t: 2.25, angles: {LShoulderPitch: 1.55, LShoulderRoll: 0.12, LElbowYaw: -1.2, LElbowRoll: -0.5, LWristYaw: 0.0, LHand: 0.3, RShoulderPitch: -0.9, RShoulderRoll: -0.75, RElbowYaw: 1.6, RElbowRoll: 0.6, RWristYaw: -0.0, RHand: 1.0}}
        - {t: 2.6, angles: {LShoulderPitch: 1.55, LShoulderRoll: 0.12, LElbowYaw: -1.2, LElbowRoll: -0.5, LWristYaw: 0.0, LHand: 0.3, RShoulderPitch: -0.9, RShoulderRoll: -0.35, RElbowYaw: 1.6, RElbowRoll: 1.0, RWristYaw: -0.0, RHand: 1.0}}
        - {t: 2.95, angles: {LShoulderPitch: 1.55, LShoulderRoll: 0.12, LElbowYaw: -1.2, LElbowRoll: -0.5, LWristYaw: 0.0, LHand: 0.3, RShoulderPitch: -0.9, RShoulderRoll: -0.75, RElbowYaw: 1.6, RElbowRoll: 0.6, RWristYaw: -0.0, RHand: 1.0}}
        - {t: 3.3, angles: {LShoulderPitch: 1.55, LShoulderRoll: 0.12, LElbowYaw: -1.2, LElbowRoll: -0.5, LWristYaw: 0.0, LHand: 0.3, RShoulderPitch: -0.9, RShoulderRoll: -0.35, RElbowYaw: 1.6, RElbowRoll: 1.0, RWristYaw: -0.0, RHand: 1.0}}
  clap:
    labels: {fr: "Bravo", en: "Clap"}
    definition: "Both hands meet in front of the body, belly to face, side by side or one coming down on the other, and part again a little (not out to the sides), at least twice within about three seconds; hands held together or rubbed, lifted together (arm curls), or straight arms over the head do not count."
    kind: movement
    mirror_ok: true
    generator: clap
    gesture:
      keyframes:
        - {t: 1.0, angles: {LShoulderPitch: 0.5, LShoulderRoll: 0.45, LElbowYaw: -1.4, LElbowRoll: -0.6, LWristYaw: 0.0, LHand: 1.0, RShoulderPitch: 0.5, RShoulderRoll: -0.45, RElbowYaw: 1.4, RElbowRoll: 0.6, RWristYaw: -0.0, RHand: 1.0}}
        - {t: 1.35, angles: {LShoulderPitch: 0.5, LShoulderRoll: 0.02, LElbowYaw: -1.4, LElbowRoll: -0.9, LWristYaw: 0.0, LHand: 1.0, RShoulderPitch: 0.5, RShoulderRoll: -0.02, RElbowYaw: 1.4, RElbowRoll: 0.9, RWristYaw: -0.0, RHand: 1.0}}
        - {t: 1.7, angles: {LShoulderPitch: 0.5, LShoulderRoll: 0.45, LElbowYaw: -1.4, LElbowRoll: -0.6, LWristYaw: 0.0, LHand: 1.0, RShoulderPitch: 0.5, RShoulderRoll: -0.45, RElbowYaw: 1.4, RElbowRoll: 0.6, RWristYaw: -0.0, RHand: 1.0}}
        - {t: 2.05, angles: {LShoulderPitch: 0.5, LShoulderRoll: 0.02, LElbowYaw: -1.4, LElbowRoll: -0.9, LWristYaw: 0.0, LHand: 1.0, RShoulderPitch: 0.5, RShoulderRoll: -0.02, RElbowYaw: 1.4, RElbowRoll: 0.9, RWristYaw: -0.0, RHand: 1.0}}
        - {t: 2.4, angles: {LShoulderPitch: 0.5, LShoulderRoll: 0.45, LElbowYaw: -1.4, LElbowRoll: -0.6, LWristYaw: 0.0, LHand: 1.0, RShoulderPitch: 0.5, RShoulderRoll: -0.45, RElbowYaw: 1.4, RElbowRoll: 0.6, RWristYaw: -0.0, RHand: 1.0}}
        - {t: 2.75, angles: {LShoulderPitch: 0.5, LShoulderRoll: 0.02, LElbowYaw: -1.4, LElbowRoll: -0.9, LWristYaw: 0.0, LHand: 1.0, RShoulderPitch: 0.5, RShoulderRoll: -0.02, RElbowYaw: 1.4, RElbowRoll: 0.9, RWristYaw: -0.0, RHand: 1.0}}
        - {t: 3.1, angles: {LShoulderPitch: 0.5, LShoulderRoll: 0.45, LElbowYaw: -1.4, LElbowRoll: -0.6, LWristYaw: 0.0, LHand: 1.0, RShoulderPitch: 0.5, RShoulderRoll: -0.45, RElbowYaw: 1.4, RElbowRoll: 0.6, RWristYaw: -0.0, RHand: 1.0}}
  flap:
    labels: {fr: "Vole comme un oiseau", en: "Fly like a bird"}
    definition: "Both arms out at the sides, going up and down together at least twice like wings, the hands rising to about shoulder height and coming down again, never folding together in front; one arm alone, or the arms swung over the head, does not count."
    kind: movement
    mirror_ok: true
    generator: flap
    gesture:
      keyframes:
        - {t: 1.0, angles: {LShoulderPitch: 1.4, LShoulderRoll: 0.45, LElbowYaw: -1.2, LElbowRoll: -0.2, LWristYaw: 0.0, LHand: 1.0, RShoulderPitch: 1.4, RShoulderRoll: -0.45, RElbowYaw: 1.2, RElbowRoll: 0.2, RWristYaw: -0.0, RHand: 1.0}}
        - {t: 1.5, angles: {LShoulderPitch: 1.3, LShoulderRoll: 1.45, LElbowYaw: -1.2, LElbowRoll: -0.2, LWristYaw: 0.0, LHand: 1.0, RShoulderPitch: 1.3, RShoulderRoll: -1.45, RElbowYaw: 1.2, RElbowRoll: 0.2, RWristYaw: -0.0, RHand: 1.0}}
        - {t: 2.0, angles: {LShoulderPitch: 1.4, LShoulderRoll: 0.45, LElbowYaw: -1.2, LElbowRoll: -0.2, LWristYaw: 0.0, LHand: 1.0, RShoulderPitch: 1.4, RShoulderRoll: -0.45, RElbowYaw: 1.2, RElbowRoll: 0.2, RWristYaw: -0.0, RHand: 1.0}}
        - {t: 2.5, angles: {LShoulderPitch: 1.3, LShoulderRoll: 1.45, LElbowYaw: -1.2, LElbowRoll: -0.2, LWristYaw: 0.0, LHand: 1.0, RShoulderPitch: 1.3, RShoulderRoll: -1.45, RElbowYaw: 1.2, RElbowRoll: 0.2, RWristYaw: -0.0, RHand: 1.0}}
        - {t: 3.0, angles: {LShoulderPitch: 1.4, LShoulderRoll: 0.45, LElbowYaw: -1.2, LElbowRoll: -0.2, LWristYaw: 0.0, LHand: 1.0, RShoulderPitch: 1.4, RShoulderRoll: -0.45, RElbowYaw: 1.2, RElbowRoll: 0.2, RWristYaw: -0.0, RHand: 1.0}}
        - {t: 3.5, angles: {LShoulderPitch: 1.3, LShoulderRoll: 1.45, LElbowYaw: -1.2, LElbowRoll: -0.2, LWristYaw: 0.0, LHand: 1.0, RShoulderPitch: 1.3, RShoulderRoll: -1.45, RElbowYaw: 1.2, RElbowRoll: 0.2, RWristYaw: -0.0, RHand: 1.0}}
        - {t: 4.0, angles: {LShoulderPitch: 1.4, LShoulderRoll: 0.45, LElbowYaw: -1.2, LElbowRoll: -0.2, LWristYaw: 0.0, LHand: 1.0, RShoulderPitch: 1.4, RShoulderRoll: -0.45, RElbowYaw: 1.2, RElbowRoll: 0.2, RWristYaw: -0.0, RHand: 1.0}}
  swim:
    labels: {fr: "Nage", en: "Swim"}
    definition: "Arm strokes as if swimming, standing, at least twice: both hands together reaching forward and sweeping wide out to the sides (breaststroke), or each straight arm in turn going up over the head and round, out past its shoulder on the way (not straight up like a ladder), down to the hip (crawl)."
    kind: movement
    mirror_ok: true
    generator: swim
    gesture:
      keyframes:
        - {t: 1.2, angles: {LShoulderPitch: 0.25, LShoulderRoll: 0.05, LElbowYaw: -1.3, LElbowRoll: -0.1, LWristYaw: 0.0, LHand: 1.0, RShoulderPitch: 0.25, RShoulderRoll: -0.05, RElbowYaw: 1.3, RElbowRoll: 0.1, RWristYaw: -0.0, RHand: 1.0}}
        - {t: 1.8, angles: {LShoulderPitch: 0.35, LShoulderRoll: 1.1, LElbowYaw: -1.3, LElbowRoll: -0.3, LWristYaw: 0.0, LHand: 1.0, RShoulderPitch: 0.35, RShoulderRoll: -1.1, RElbowYaw: 1.3, RElbowRoll: 0.3, RWristYaw: -0.0, RHand: 1.0}}
        - {t: 2.4, angles: {LShoulderPitch: 0.85, LShoulderRoll: 0.35, LElbowYaw: -1.3, LElbowRoll: -1.3, LWristYaw: 0.0, LHand: 1.0, RShoulderPitch: 0.85, RShoulderRoll: -0.35, RElbowYaw: 1.3, RElbowRoll: 1.3, RWristYaw: -0.0, RHand: 1.0}}
        - {t: 3.0, angles: {LShoulderPitch: 0.25, LShoulderRoll: 0.05, LElbowYaw: -1.3, LElbowRoll: -0.1, LWristYaw: 0.0, LHand: 1.0, RShoulderPitch: 0.25, RShoulderRoll: -0.05, RElbowYaw: 1.3, RElbowRoll: 0.1, RWristYaw: -0.0, RHand: 1.0}}
        - {t: 3.6, angles: {LShoulderPitch: 0.35, LShoulderRoll: 1.1, LElbowYaw: -1.3, LElbowRoll: -0.3, LWristYaw: 0.0, LHand: 1.0, RShoulderPitch: 0.35, RShoulderRoll: -1.1, RElbowYaw: 1.3, RElbowRoll: 0.3, RWristYaw: -0.0, RHand: 1.0}}
        - {t: 4.2, angles: {LShoulderPitch: 0.85, LShoulderRoll: 0.35, LElbowYaw: -1.3, LElbowRoll: -1.3, LWristYaw: 0.0, LHand: 1.0, RShoulderPitch: 0.85, RShoulderRoll: -0.35, RElbowYaw: 1.3, RElbowRoll: 1.3, RWristYaw: -0.0, RHand: 1.0}}
        - {t: 4.8, angles: {LShoulderPitch: 0.25, LShoulderRoll: 0.05, LElbowYaw: -1.3, LElbowRoll: -0.1, LWristYaw: 0.0, LHand: 1.0, RShoulderPitch: 0.25, RShoulderRoll: -0.05, RElbowYaw: 1.3, RElbowRoll: 0.1, RWristYaw: -0.0, RHand: 1.0}}
        - {t: 5.4, angles: {LShoulderPitch: 0.35, LShoulderRoll: 1.1, LElbowYaw: -1.3, LElbowRoll: -0.3, LWristYaw: 0.0, LHand: 1.0, RShoulderPitch: 0.35, RShoulderRoll: -1.1, RElbowYaw: 1.3, RElbowRoll: 0.3, RWristYaw: -0.0, RHand: 1.0}}
        - {t: 6.0, angles: {LShoulderPitch: 0.85, LShoulderRoll: 0.35, LElbowYaw: -1.3, LElbowRoll: -1.3, LWristYaw: 0.0, LHand: 1.0, RShoulderPitch: 0.85, RShoulderRoll: -0.35, RElbowYaw: 1.3, RElbowRoll: 1.3, RWristYaw: -0.0, RHand: 1.0}}
        - {t: 6.6, angles: {LShoulderPitch: 0.25, LShoulderRoll: 0.05, LElbowYaw: -1.3, LElbowRoll: -0.1, LWristYaw: 0.0, LHand: 1.0, RShoulderPitch: 0.25, RShoulderRoll: -0.05, RElbowYaw: 1.3, RElbowRoll: 0.1, RWristYaw: -0.0, RHand: 1.0}}
  jump:
    labels: {fr: "Saute", en: "Jump"}
    definition: "The whole body springs up and comes down: both feet leave the floor, the hips rising clearly above where they stood, at least once (the arms may swing up); a bob of the knees with the feet down, a squat, or a landing feet apart with the arms up (a jumping jack) does not count."
    kind: movement
    mirror_ok: true
    generator: jump
    gesture:
      keyframes:
        - {t: 0.8, angles: {LShoulderPitch: 1.6, LShoulderRoll: 0.2, LElbowYaw: -1.2, LElbowRoll: -0.3, LWristYaw: 0.0, LHand: 0.6, RShoulderPitch: 1.6, RShoulderRoll: -0.2, RElbowYaw: 1.2, RElbowRoll: 0.3, RWristYaw: -0.0, RHand: 0.6, KneePitch: 0.2, HipPitch: -0.15}}
        - {t: 1.9, angles: {LShoulderPitch: -0.6, LShoulderRoll: 0.35, LElbowYaw: -1.2, LElbowRoll: -0.2, LWristYaw: 0.0, LHand: 1.0, RShoulderPitch: -0.6, RShoulderRoll: -0.35, RElbowYaw: 1.2, RElbowRoll: 0.2, RWristYaw: -0.0, RHand: 1.0, KneePitch: 0.0, HipPitch: 0.0}}
        - {t: 3.0, angles: {LShoulderPitch: 1.6, LShoulderRoll: 0.2, LElbowYaw: -1.2, LElbowRoll: -0.3, LWristYaw: 0.0, LHand: 0.6, RShoulderPitch: 1.6, RShoulderRoll: -0.2, RElbowYaw: 1.2, RElbowRoll: 0.3, RWristYaw: -0.0, RHand: 0.6, KneePitch: 0.2, HipPitch: -0.15}}
        - {t: 4.1, angles: {LShoulderPitch: -0.6, LShoulderRoll: 0.35, LElbowYaw: -1.2, LElbowRoll: -0.2, LWristYaw: 0.0, LHand: 1.0, RShoulderPitch: -0.6, RShoulderRoll: -0.35, RElbowYaw: 1.2, RElbowRoll: 0.2, RWristYaw: -0.0, RHand: 1.0, KneePitch: 0.0, HipPitch: 0.0}}
        - {t: 5.2, angles: {LShoulderPitch: 1.55, LShoulderRoll: 0.12, LElbowYaw: -1.2, LElbowRoll: -0.5, LWristYaw: 0.0, LHand: 0.3, RShoulderPitch: 1.55, RShoulderRoll: -0.12, RElbowYaw: 1.2, RElbowRoll: 0.5, RWristYaw: -0.0, RHand: 0.3, KneePitch: 0.0, HipPitch: 0.0}}
  march:
    labels: {fr: "Marche sur place", en: "March"}
    definition: "Walking in place: the knees lift in turn, each at least twice, each foot clearly leaving the floor (a few centimetres) and coming down, the body upright where it is, the hands below the head (not climbing); a shuffle with the feet hardly lifting, or swinging the arms alone, does not count."
    kind: movement
    mirror_ok: true
    generator: march
    gesture:
      keyframes:
        - {t: 0.8, angles: {LShoulderPitch: 0.7, LShoulderRoll: 0.15, LElbowYaw: -1.2, LElbowRoll: -1.0, LWristYaw: 0.0, LHand: 0.3, RShoulderPitch: 1.8, RShoulderRoll: -0.15, RElbowYaw: 1.2, RElbowRoll: 1.0, RWristYaw: -0.0, RHand: 0.3}}
        - {t: 1.35, angles: {LShoulderPitch: 1.8, LShoulderRoll: 0.15, LElbowYaw: -1.2, LElbowRoll: -1.0, LWristYaw: 0.0, LHand: 0.3, RShoulderPitch: 0.7, RShoulderRoll: -0.15, RElbowYaw: 1.2, RElbowRoll: 1.0, RWristYaw: -0.0, RHand: 0.3}}
        - {t: 1.9, angles: {LShoulderPitch: 0.7, LShoulderRoll: 0.15, LElbowYaw: -1.2, LElbowRoll: -1.0, LWristYaw: 0.0, LHand: 0.3, RShoulderPitch: 1.8, RShoulderRoll: -0.15, RElbowYaw: 1.2, RElbowRoll: 1.0, RWristYaw: -0.0, RHand: 0.3}}
        - {t: 2.45, angles: {LShoulderPitch: 1.8, LShoulderRoll: 0.15, LElbowYaw: -1.2, LElbowRoll: -1.0, LWristYaw: 0.0, LHand: 0.3, RShoulderPitch: 0.7, RShoulderRoll: -0.15, RElbowYaw: 1.2, RElbowRoll: 1.0, RWristYaw: -0.0, RHand: 0.3}}
        - {t: 3.0, angles: {LShoulderPitch: 0.7, LShoulderRoll: 0.15, LElbowYaw: -1.2, LElbowRoll: -1.0, LWristYaw: 0.0, LHand: 0.3, RShoulderPitch: 1.8, RShoulderRoll: -0.15, RElbowYaw: 1.2, RElbowRoll: 1.0, RWristYaw: -0.0, RHand: 0.3}}
        - {t: 3.55, angles: {LShoulderPitch: 1.8, LShoulderRoll: 0.15, LElbowYaw: -1.2, LElbowRoll: -1.0, LWristYaw: 0.0, LHand: 0.3, RShoulderPitch: 0.7, RShoulderRoll: -0.15, RElbowYaw: 1.2, RElbowRoll: 1.0, RWristYaw: -0.0, RHand: 0.3}}
        - {t: 4.1, angles: {LShoulderPitch: 0.7, LShoulderRoll: 0.15, LElbowYaw: -1.2, LElbowRoll: -1.0, LWristYaw: 0.0, LHand: 0.3, RShoulderPitch: 1.8, RShoulderRoll: -0.15, RElbowYaw: 1.2, RElbowRoll: 1.0, RWristYaw: -0.0, RHand: 0.3}}
  climb:
    labels: {fr: "Grimpe à l'échelle", en: "Climb the ladder"}
    definition: "Climbing an imaginary ladder: the hands take turns reaching up above the head, each straight above its own shoulder like holding a ladder's rails, at least twice each, the other hand lower meanwhile; the knees may lift in turn too."
    kind: movement
    mirror_ok: true
    generator: climb
    gesture:
      keyframes:
        - {t: 1.2, angles: {LShoulderPitch: -1.2, LShoulderRoll: 0.15, LElbowYaw: -1.0, LElbowRoll: -0.3, LWristYaw: 0.0, LHand: 0.3, RShoulderPitch: -0.1, RShoulderRoll: -0.15, RElbowYaw: 1.0, RElbowRoll: 1.2, RWristYaw: -0.0, RHand: 0.3}}
        - {t: 1.95, angles: {LShoulderPitch: -0.1, LShoulderRoll: 0.15, LElbowYaw: -1.0, LElbowRoll: -1.2, LWristYaw: 0.0, LHand: 0.3, RShoulderPitch: -1.2, RShoulderRoll: -0.15, RElbowYaw: 1.0, RElbowRoll: 0.3, RWristYaw: -0.0, RHand: 0.3}}
        - {t: 2.7, angles: {LShoulderPitch: -1.2, LShoulderRoll: 0.15, LElbowYaw: -1.0, LElbowRoll: -0.3, LWristYaw: 0.0, LHand: 0.3, RShoulderPitch: -0.1, RShoulderRoll: -0.15, RElbowYaw: 1.0, RElbowRoll: 1.2, RWristYaw: -0.0, RHand: 0.3}}
        - {t: 3.45, angles: {LShoulderPitch: -0.1, LShoulderRoll: 0.15, LElbowYaw: -1.0, LElbowRoll: -1.2, LWristYaw: 0.0, LHand: 0.3, RShoulderPitch: -1.2, RShoulderRoll: -0.15, RElbowYaw: 1.0, RElbowRoll: 0.3, RWristYaw: -0.0, RHand: 0.3}}
        - {t: 4.2, angles: {LShoulderPitch: -1.2, LShoulderRoll: 0.15, LElbowYaw: -1.0, LElbowRoll: -0.3, LWristYaw: 0.0, LHand: 0.3, RShoulderPitch: -0.1, RShoulderRoll: -0.15, RElbowYaw: 1.0, RElbowRoll: 1.2, RWristYaw: -0.0, RHand: 0.3}}
        - {t: 4.95, angles: {LShoulderPitch: -0.1, LShoulderRoll: 0.15, LElbowYaw: -1.0, LElbowRoll: -1.2, LWristYaw: 0.0, LHand: 0.3, RShoulderPitch: -1.2, RShoulderRoll: -0.15, RElbowYaw: 1.0, RElbowRoll: 0.3, RWristYaw: -0.0, RHand: 0.3}}
  beckon:
    labels: {fr: "Viens ici", en: "Come here"}
    definition: "Come here: one hand held out in front at chest or waist height, palm up, the forearm drawn in toward the body and out again at least three times, pivoting at the elbow; a hand raised at the shoulder, pushed out (stop), pointing, or the whole arm pushed and pulled does not count."
    kind: movement
    mirror_ok: true
    generator: beckon
    gesture:
      keyframes:
        - {t: 1.0, angles: {LShoulderPitch: 1.55, LShoulderRoll: 0.12, LElbowYaw: -1.2, LElbowRoll: -0.5, LWristYaw: 0.0, LHand: 0.3, RShoulderPitch: 0.6, RShoulderRoll: -0.2, RElbowYaw: 1.8, RElbowRoll: 0.4, RWristYaw: 1.2, RHand: 1.0}}
        - {t: 1.45, angles: {LShoulderPitch: 1.55, LShoulderRoll: 0.12, LElbowYaw: -1.2, LElbowRoll: -0.5, LWristYaw: 0.0, LHand: 0.3, RShoulderPitch: 0.6, RShoulderRoll: -0.2, RElbowYaw: 1.8, RElbowRoll: 1.25, RWristYaw: 1.2, RHand: 0.4}}
        - {t: 1.9, angles: {LShoulderPitch: 1.55, LShoulderRoll: 0.12, LElbowYaw: -1.2, LElbowRoll: -0.5, LWristYaw: 0.0, LHand: 0.3, RShoulderPitch: 0.6, RShoulderRoll: -0.2, RElbowYaw: 1.8, RElbowRoll: 0.4, RWristYaw: 1.2, RHand: 1.0}}
        - {t: 2.35, angles: {LShoulderPitch: 1.55, LShoulderRoll: 0.12, LElbowYaw: -1.2, LElbowRoll: -0.5, LWristYaw: 0.0, LHand: 0.3, RShoulderPitch: 0.6, RShoulderRoll: -0.2, RElbowYaw: 1.8, RElbowRoll: 1.25, RWristYaw: 1.2, RHand: 0.4}}
        - {t: 2.8, angles: {LShoulderPitch: 1.55, LShoulderRoll: 0.12, LElbowYaw: -1.2, LElbowRoll: -0.5, LWristYaw: 0.0, LHand: 0.3, RShoulderPitch: 0.6, RShoulderRoll: -0.2, RElbowYaw: 1.8, RElbowRoll: 0.4, RWristYaw: 1.2, RHand: 1.0}}
        - {t: 3.25, angles: {LShoulderPitch: 1.55, LShoulderRoll: 0.12, LElbowYaw: -1.2, LElbowRoll: -0.5, LWristYaw: 0.0, LHand: 0.3, RShoulderPitch: 0.6, RShoulderRoll: -0.2, RElbowYaw: 1.8, RElbowRoll: 1.25, RWristYaw: 1.2, RHand: 0.4}}
        - {t: 3.7, angles: {LShoulderPitch: 1.55, LShoulderRoll: 0.12, LElbowYaw: -1.2, LElbowRoll: -0.5, LWristYaw: 0.0, LHand: 0.3, RShoulderPitch: 0.6, RShoulderRoll: -0.2, RElbowYaw: 1.8, RElbowRoll: 0.4, RWristYaw: 1.2, RHand: 1.0}}
  jumping_jacks:
    labels: {fr: "Saut en étoile", en: "Jumping jacks"}
    definition: "The arms swing from the sides up above the head and back down at least twice, the feet jumping apart as the arms go up and together as they come down; the arms alone, the feet still, do not count."
    kind: movement
    mirror_ok: true
    generator: jumping_jacks
    gesture:
      keyframes:
        - {t: 0.4, angles: {LShoulderPitch: 1.45, LShoulderRoll: 0.3, LElbowYaw: -1.2, LElbowRoll: -0.1, LWristYaw: 0.0, LHand: 1.0, RShoulderPitch: 1.45, RShoulderRoll: -0.3, RElbowYaw: 1.2, RElbowRoll: 0.1, RWristYaw: -0.0, RHand: 1.0, KneePitch: 0.0}}
        - {t: 1.5, angles: {LShoulderPitch: -0.9, LShoulderRoll: 0.5, LElbowYaw: -1.2, LElbowRoll: -0.1, LWristYaw: 0.0, LHand: 1.0, RShoulderPitch: -0.9, RShoulderRoll: -0.5, RElbowYaw: 1.2, RElbowRoll: 0.1, RWristYaw: -0.0, RHand: 1.0, KneePitch: 0.1}}
        - {t: 2.6, angles: {LShoulderPitch: 1.45, LShoulderRoll: 0.3, LElbowYaw: -1.2, LElbowRoll: -0.1, LWristYaw: 0.0, LHand: 1.0, RShoulderPitch: 1.45, RShoulderRoll: -0.3, RElbowYaw: 1.2, RElbowRoll: 0.1, RWristYaw: -0.0, RHand: 1.0, KneePitch: 0.0}}
        - {t: 3.7, angles: {LShoulderPitch: -0.9, LShoulderRoll: 0.5, LElbowYaw: -1.2, LElbowRoll: -0.1, LWristYaw: 0.0, LHand: 1.0, RShoulderPitch: -0.9, RShoulderRoll: -0.5, RElbowYaw: 1.2, RElbowRoll: 0.1, RWristYaw: -0.0, RHand: 1.0, KneePitch: 0.1}}
        - {t: 4.8, angles: {LShoulderPitch: 1.45, LShoulderRoll: 0.3, LElbowYaw: -1.2, LElbowRoll: -0.1, LWristYaw: 0.0, LHand: 1.0, RShoulderPitch: 1.45, RShoulderRoll: -0.3, RElbowYaw: 1.2, RElbowRoll: 0.1, RWristYaw: -0.0, RHand: 1.0, KneePitch: 0.0}}
  bow:
    labels: {fr: "Révérence", en: "Bow"}
    definition: "Bending forward from the hips, the head and shoulders going down clearly toward the knees, then coming back up; the hands stay above the knees (reaching lower is touching the toes) and the feet stay on the floor."
    kind: movement
    mirror_ok: true
    generator: bow
    gesture:
      keyframes:
        - {t: 1.2, angles: {LShoulderPitch: 1.55, LShoulderRoll: 0.12, LElbowYaw: -1.2, LElbowRoll: -0.5, LWristYaw: 0.0, LHand: 0.3, RShoulderPitch: 1.55, RShoulderRoll: -0.12, RElbowYaw: 1.2, RElbowRoll: 0.5, RWristYaw: -0.0, RHand: 0.3, HipPitch: -0.45, HeadPitch: 0.3}}
        - {t: 2.4, angles: {LShoulderPitch: 1.55, LShoulderRoll: 0.12, LElbowYaw: -1.2, LElbowRoll: -0.5, LWristYaw: 0.0, LHand: 0.3, RShoulderPitch: 1.55, RShoulderRoll: -0.12, RElbowYaw: 1.2, RElbowRoll: 0.5, RWristYaw: -0.0, RHand: 0.3, HipPitch: -0.45, HeadPitch: 0.3}}
        - {t: 3.6, angles: {LShoulderPitch: 1.55, LShoulderRoll: 0.12, LElbowYaw: -1.2, LElbowRoll: -0.5, LWristYaw: 0.0, LHand: 0.3, RShoulderPitch: 1.55, RShoulderRoll: -0.12, RElbowYaw: 1.2, RElbowRoll: 0.5, RWristYaw: -0.0, RHand: 0.3, HipPitch: 0.0, HeadPitch: -0.1}}
  touch_toes:
    labels: {fr: "Touche tes pieds", en: "Touch your toes"}
    definition: "Bending forward and down until one hand or both reach below the knees (the shins, the feet or the floor), the legs straight or bent, then standing up again; a lunge or a crouch with the back upright, or a jump's crouch, does not count."
    kind: movement
    mirror_ok: true
    generator: touch_toes
    gesture:
      keyframes:
        - {t: 1.4, angles: {LShoulderPitch: 1.1, LShoulderRoll: 0.1, LElbowYaw: -1.2, LElbowRoll: -0.05, LWristYaw: 0.0, LHand: 1.0, RShoulderPitch: 1.1, RShoulderRoll: -0.1, RElbowYaw: 1.2, RElbowRoll: 0.05, RWristYaw: -0.0, RHand: 1.0, HipPitch: -0.8, KneePitch: 0.3, HeadPitch: 0.3}}
        - {t: 2.6, angles: {LShoulderPitch: 1.1, LShoulderRoll: 0.1, LElbowYaw: -1.2, LElbowRoll: -0.05, LWristYaw: 0.0, LHand: 1.0, RShoulderPitch: 1.1, RShoulderRoll: -0.1, RElbowYaw: 1.2, RElbowRoll: 0.05, RWristYaw: -0.0, RHand: 1.0, HipPitch: -0.8, KneePitch: 0.3, HeadPitch: 0.3}}
        - {t: 4.0, angles: {LShoulderPitch: 1.55, LShoulderRoll: 0.12, LElbowYaw: -1.2, LElbowRoll: -0.5, LWristYaw: 0.0, LHand: 0.3, RShoulderPitch: 1.55, RShoulderRoll: -0.12, RElbowYaw: 1.2, RElbowRoll: 0.5, RWristYaw: -0.0, RHand: 0.3, HipPitch: 0.0, KneePitch: 0.0, HeadPitch: -0.1}}
  knock:
    labels: {fr: "Toc toc", en: "Knock"}
    definition: "Knocking on a door: one fist raised in front at about shoulder or head height, the elbow bent and the forearm up, rapping forward and back in small quick raps (2 to 6 a second), at least three, either hand; a hand pushed out and held, a stretched arm pointing, or a slow or wide swing does not count."
    kind: movement
    mirror_ok: true
    generator: knock
    gesture:
      keyframes:
        - {t: 1.2, angles: {LShoulderPitch: 1.55, LShoulderRoll: 0.12, LElbowYaw: -1.2, LElbowRoll: -0.5, LWristYaw: 0.0, LHand: 0.3, RShoulderPitch: -0.1, RShoulderRoll: -0.25, RElbowYaw: 0.3, RElbowRoll: 1.4, RWristYaw: -0.0, RHand: 0.0}}
        - {t: 1.45, angles: {LShoulderPitch: 1.55, LShoulderRoll: 0.12, LElbowYaw: -1.2, LElbowRoll: -0.5, LWristYaw: 0.0, LHand: 0.3, RShoulderPitch: 0.15, RShoulderRoll: -0.25, RElbowYaw: 0.3, RElbowRoll: 1.1, RWristYaw: -0.0, RHand: 0.0}}
        - {t: 1.7, angles: {LShoulderPitch: 1.55, LShoulderRoll: 0.12, LElbowYaw: -1.2, LElbowRoll: -0.5, LWristYaw: 0.0, LHand: 0.3, RShoulderPitch: -0.1, RShoulderRoll: -0.25, RElbowYaw: 0.3, RElbowRoll: 1.4, RWristYaw: -0.0, RHand: 0.0}}
        - {t: 1.95, angles: {LShoulderPitch: 1.55, LShoulderRoll: 0.12, LElbowYaw: -1.2, LElbowRoll: -0.5, LWristYaw: 0.0, LHand: 0.3, RShoulderPitch: 0.15, RShoulderRoll: -0.25, RElbowYaw: 0.3, RElbowRoll: 1.1, RWristYaw: -0.0, RHand: 0.0}}
        - {t: 2.2, angles: {LShoulderPitch: 1.55, LShoulderRoll: 0.12, LElbowYaw: -1.2, LElbowRoll: -0.5, LWristYaw: 0.0, LHand: 0.3, RShoulderPitch: -0.1, RShoulderRoll: -0.25, RElbowYaw: 0.3, RElbowRoll: 1.4, RWristYaw: -0.0, RHand: 0.0}}
        - {t: 2.45, angles: {LShoulderPitch: 1.55, LShoulderRoll: 0.12, LElbowYaw: -1.2, LElbowRoll: -0.5, LWristYaw: 0.0, LHand: 0.3, RShoulderPitch: 0.15, RShoulderRoll: -0.25, RElbowYaw: 0.3, RElbowRoll: 1.1, RWristYaw: -0.0, RHand: 0.0}}
        - {t: 2.7, angles: {LShoulderPitch: 1.55, LShoulderRoll: 0.12, LElbowYaw: -1.2, LElbowRoll: -0.5, LWristYaw: 0.0, LHand: 0.3, RShoulderPitch: -0.1, RShoulderRoll: -0.25, RElbowYaw: 0.3, RElbowRoll: 1.4, RWristYaw: -0.0, RHand: 0.0}}
