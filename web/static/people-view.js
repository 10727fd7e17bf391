// The dashboard's live view of everyone in the camera's view: the session's child highlighted
// and labelled, the others greyed; a click on a skeleton makes that person the child
// (POST /api/people/child). Skeletons only, never images. Modern JS (the laptop's page).
"use strict";

(function (global) {
  const CHILD = { bone: "#3ebd93", joint: "#ffd166", label: "#3ebd93" };
  const OTHER = { bone: "#616e7c", joint: "#9aa5b1", label: "#cbd2d9" };

  /** Canvas transform of source-image pixels: the image grown to take in everyone, fitted. */
  function fit(canvas, obs) {
    const { iw, ih } = sourceSize(obs);
    const people = (obs && obs.people) || [];
    const box = global.ComptineSkeleton.viewBox(iw, ih, people.map((p) => p.skeleton));
    return { box, ...global.ComptineSkeleton.fit(canvas, box) };
  }

  function sourceSize(obs) {
    return { iw: (obs && obs.width) || 640, ih: (obs && obs.height) || 480 };
  }

  /**
   * Draw everyone of an observation payload ({people, child_id, child_state, width, height}).
   * @param {HTMLCanvasElement} canvas
   * @param {Object} obs
   */
  function draw(canvas, obs) {
    const { iw, ih } = sourceSize(obs);
    const people = (obs && obs.people) || [];
    const ctx = canvas.getContext("2d");
    ctx.clearRect(0, 0, canvas.width, canvas.height);
    // Others first, the child on top.
    const ordered = [...people].sort((a, b) => Number(a.child) - Number(b.child));
    const { box } = fit(canvas, obs);
    for (const p of ordered) {
      const colours = p.child ? CHILD : OTHER;
      global.ComptineSkeleton.draw(canvas, p.skeleton, {
        width: iw, height: ih, clear: false, bone: colours.bone, joint: colours.joint, box,
        lineWidth: p.child ? 6 : 3,
      });
      label(canvas, obs, p, colours.label);
    }
    status(canvas, obs, people.length);
  }

  function label(canvas, obs, p, colour) {
    const ctx = canvas.getContext("2d");
    const { k, ox, oy } = fit(canvas, obs);
    const [x0, y0, , y1] = p.box;
    const text = p.child ? _("child · {id}", { id: p.id }) : _("person {id}", { id: p.id });
    ctx.font = p.child ? "bold 22px system-ui" : "18px system-ui";
    ctx.textAlign = "left";
    const x = Math.max(4, ox + x0 * k);
    // The child's label above the head, the others' under the feet: close people's labels
    // do not overlap.
    const y = p.child ? Math.max(22, oy + y0 * k - 8) : Math.min(canvas.height - 40, oy + y1 * k + 24);
    ctx.fillStyle = "rgba(31, 41, 51, 0.75)";
    ctx.fillRect(x - 3, y - 20, ctx.measureText(text).width + 6, 26);
    ctx.fillStyle = colour;
    ctx.fillText(text, x, y);
  }

  function status(canvas, obs, count) {
    const ctx = canvas.getContext("2d");
    let text = "";
    if (!count) text = obs && obs.person_visible === false ? _("nobody in view") : _("no skeleton");
    else if (obs.child_state === "lost") {
      text = _("child ({id}) not in view — click the child to pick", { id: obs.child_id });
    } else if (obs.child_state === "waiting") text = _("click the child's skeleton");
    else if (count > 1) text = _("click a skeleton to change who the child is");
    if (!text) return;
    ctx.font = "18px system-ui";
    ctx.textAlign = "center";
    ctx.fillStyle = obs && obs.child_state === "lost" ? "#f0b429" : "#9aa5b1";
    ctx.fillText(text, canvas.width / 2, canvas.height - 14);
  }

  /** The person under a click (box containing it, smallest first), or null. */
  function personAt(canvas, obs, clientX, clientY) {
    const rect = canvas.getBoundingClientRect();
    // The canvas is drawn at its own size and shown scaled (object-fit: contain).
    const scale = Math.min(rect.width / canvas.width, rect.height / canvas.height);
    const cx = (clientX - rect.left - (rect.width - canvas.width * scale) / 2) / scale;
    const cy = (clientY - rect.top - (rect.height - canvas.height * scale) / 2) / scale;
    const { k, ox, oy } = fit(canvas, obs);
    const x = (cx - ox) / k;
    const y = (cy - oy) / k;
    const margin = 20 / k;
    const hits = ((obs && obs.people) || []).filter((p) => {
      const [x0, y0, x1, y1] = p.box;
      return x >= x0 - margin && x <= x1 + margin && y >= y0 - margin && y <= y1 + margin;
    });
    hits.sort((a, b) => (a.box[2] - a.box[0]) * (a.box[3] - a.box[1]) - (b.box[2] - b.box[0]) * (b.box[3] - b.box[1]));
    return hits[0] || null;
  }

  /**
   * Make clicks on the canvas pick the child.
   * @param {HTMLCanvasElement} canvas
   * @param {() => Object} latest the latest observation payload
   * @param {(err: Error|null, picked?: Object) => void} done told of the answer
   */
  function enablePicking(canvas, latest, done) {
    canvas.style.cursor = "pointer";
    canvas.addEventListener("click", async (event) => {
      const person = personAt(canvas, latest(), event.clientX, event.clientY);
      if (!person || person.child) return;
      try {
        done(null, await global.api("POST", "/api/people/child", { person_id: person.id }));
      } catch (err) {
        done(err);
      }
    });
  }

  global.ComptinePeople = { draw, enablePicking, personAt, fit };
})(window);
