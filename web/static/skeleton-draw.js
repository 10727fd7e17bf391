// Draws a COCO-18 skeleton ({joint name: [x, y, confidence] | null}, source-image pixels) on a
// canvas, scaled to fit. Shared by the dashboard and the personalise page. Modern JS (laptop).
"use strict";

(function (global) {
  const BONES = [
    ["neck", "nose"], ["neck", "right_shoulder"], ["right_shoulder", "right_elbow"],
    ["right_elbow", "right_wrist"], ["neck", "left_shoulder"], ["left_shoulder", "left_elbow"],
    ["left_elbow", "left_wrist"], ["neck", "right_hip"], ["right_hip", "right_knee"],
    ["right_knee", "right_ankle"], ["neck", "left_hip"], ["left_hip", "left_knee"],
    ["left_knee", "left_ankle"], ["nose", "right_eye"], ["right_eye", "right_ear"],
    ["nose", "left_eye"], ["left_eye", "left_ear"],
  ];

  /**
   * The part of the source image to show: the whole image, grown to take in every joint (a
   * detector reports joints outside the frame: feet below it, raised hands above it), with a
   * margin, so the whole person is always in view.
   * @param {number} iw source image width
   * @param {number} ih source image height
   * @param {Array<Object|null>} skeletons joint name -> [x, y, c] or null, each
   * @returns {{x0: number, y0: number, w: number, h: number}}
   */
  function viewBox(iw, ih, skeletons) {
    let x0 = 0, y0 = 0, x1 = iw, y1 = ih;
    const margin = 0.04 * Math.max(iw, ih);
    for (const joints of skeletons) {
      for (const j of Object.values(joints || {})) {
        if (!j) continue;
        x0 = Math.min(x0, j[0] - margin); x1 = Math.max(x1, j[0] + margin);
        y0 = Math.min(y0, j[1] - margin); y1 = Math.max(y1, j[1] + margin);
      }
    }
    return { x0, y0, w: x1 - x0, h: y1 - y0 };
  }

  /** Canvas transform of source-image pixels: the view box fitted and centred. */
  function fit(canvas, box) {
    const k = Math.min(canvas.width / box.w, canvas.height / box.h);
    return { k, ox: (canvas.width - box.w * k) / 2 - box.x0 * k, oy: (canvas.height - box.h * k) / 2 - box.y0 * k };
  }

  /**
   * @param {HTMLCanvasElement} canvas
   * @param {Object|null} joints joint name -> [x, y, c] or null
   * @param {{width?: number, height?: number, empty?: string, bone?: string, joint?: string,
   *   clear?: boolean, lineWidth?: number, box?: Object}} opts
   *   the source image size (default 640x480), the text shown without a skeleton, colours;
   *   clear: false draws over what is there (several people); box: the view box (viewBox of
   *   this skeleton by default)
   */
  function drawSkeleton(canvas, joints, opts = {}) {
    const ctx = canvas.getContext("2d");
    const w = canvas.width;
    const h = canvas.height;
    if (opts.clear !== false) ctx.clearRect(0, 0, w, h);
    if (!joints) {
      if (opts.clear === false) return;
      ctx.fillStyle = "#9aa5b1";
      ctx.font = "20px system-ui";
      ctx.textAlign = "center";
      ctx.fillText(opts.empty || _("no skeleton"), w / 2, h / 2);
      return;
    }
    const iw = opts.width || 640;
    const ih = opts.height || 480;
    const { k, ox, oy } = fit(canvas, opts.box || viewBox(iw, ih, [joints]));
    const at = (name) => {
      const j = joints[name];
      return j ? [ox + j[0] * k, oy + j[1] * k] : null;
    };
    ctx.lineWidth = opts.lineWidth || 5;
    ctx.lineCap = "round";
    ctx.strokeStyle = opts.bone || "#3ebd93";
    for (const [a, b] of BONES) {
      const pa = at(a);
      const pb = at(b);
      if (!pa || !pb) continue;
      ctx.beginPath();
      ctx.moveTo(...pa);
      ctx.lineTo(...pb);
      ctx.stroke();
    }
    ctx.fillStyle = opts.joint || "#ffd166";
    for (const name of Object.keys(joints)) {
      const p = at(name);
      if (!p) continue;
      ctx.beginPath();
      ctx.arc(p[0], p[1], 4, 0, Math.PI * 2);
      ctx.fill();
    }
  }

  global.ComptineSkeleton = { BONES, draw: drawSkeleton, viewBox, fit };
})(window);
