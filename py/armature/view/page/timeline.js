// The animations on a timeline: play, pause and scrub. The pose at a time is the kit's
// (py/armature/hierarchy/animation.py, Animation.pose_at; scad/lib/animation.scad writes the same):
// each parameter eased from the keyframe at or before t to the next, by the earlier keyframe's easing,
// and held between the two keyframes' values.

export function ease(easing, u) {
  return easing === "smooth" ? u * u * (3 - 2 * u) : u;
}

export function blend(a, b, e) {
  if (e <= 0) return a;
  if (e >= 1) return b;
  return Math.min(Math.max(a + (b - a) * e, Math.min(a, b)), Math.max(a, b));
}

// animation: {name, keyframes: [{pose, time, easing, values?}], baked?}; sets: pose name -> {parameter: value}.
// A target keyframe carries its solved values; a segment the kit's solver poses (the target on a line) is
// baked: its poses sampled by the kit (assets.page_animation), blended linearly between two samples.
function keyValues(key, sets) {
  return key.values || sets[key.pose];
}

function bakedAt(samples, t) {
  let j = 0;
  while (j + 2 < samples.length && samples[j + 1].time <= t) j++;
  const s = samples[j], n = samples[j + 1];
  if (t <= s.time) return { ...s.values };
  const e = Math.min((t - s.time) / (n.time - s.time), 1);
  const out = {};
  for (const name of Object.keys(s.values)) out[name] = s.values[name] + (n.values[name] - s.values[name]) * e;
  return out;
}

export function poseAt(animation, sets, t) {
  const keys = animation.keyframes;
  const last = keys[keys.length - 1];
  if (t <= 0) return { ...keyValues(keys[0], sets) };
  if (t >= last.time) return { ...keyValues(last, sets) };
  let i = 0;
  while (i + 2 < keys.length && keys[i + 1].time <= t) i++;
  const baked = animation.baked && animation.baked[String(i)];
  if (baked) return bakedAt(baked, t);
  const start = keys[i], end = keys[i + 1];
  const e = ease(start.easing, (t - start.time) / (end.time - start.time));
  const a = keyValues(start, sets), b = keyValues(end, sets);
  const out = {};
  for (const name of Object.keys(a)) out[name] = blend(a[name], b[name], e);
  return out;
}

// The timeline's controls: an animation picker, play/pause, a scrubber and the time.
export class Timeline {
  constructor(elements, animations, sets, onPose) {
    this.el = elements;
    this.animations = animations;
    this.sets = sets;
    this.onPose = onPose;
    this.current = null;
    this.time = 0;
    this.playing = false;
    this.last = null;
    if (!animations.length) {
      this.el.root.hidden = true;
      return;
    }
    for (const a of animations) this.el.choice.add(new Option(`${a.name} (${duration(a)} s)`, a.name));
    this.el.choice.addEventListener("change", () => this.choose(this.el.choice.value));
    this.el.play.addEventListener("click", () => (this.playing ? this.pause() : this.play()));
    this.el.scrub.addEventListener("input", () => this.seek(Number(this.el.scrub.value)));
    this.choose(animations[0].name, false);
  }

  choose(name, apply = true) {
    this.pause();
    this.current = this.animations.find((a) => a.name === name) || null;
    this.el.choice.value = name;
    this.el.scrub.max = String(duration(this.current));
    if (apply) this.seek(0);
    else this.show(0);
  }

  show(t) {
    this.time = t;
    this.el.scrub.value = String(t);
    this.el.time.textContent = `${t.toFixed(2)} / ${duration(this.current).toFixed(2)} s`;
  }

  // The animation at time t: the model and the sliders take its pose.
  seek(t) {
    const d = duration(this.current);
    t = Math.min(Math.max(t, 0), d);
    this.show(t);
    this.onPose(poseAt(this.current, this.sets, t));
  }

  play() {
    if (!this.current) return;
    if (this.time >= duration(this.current)) this.seek(0);
    this.playing = true;
    this.el.play.textContent = "pause";
    this.last = null;
    const step = (now) => {
      if (!this.playing) return;
      if (this.last !== null) this.seek(this.time + (now - this.last) / 1000);
      this.last = now;
      if (this.time >= duration(this.current)) return this.pause();
      requestAnimationFrame(step);
    };
    requestAnimationFrame(step);
  }

  pause() {
    this.playing = false;
    this.el.play.textContent = "play";
  }
}

function duration(animation) {
  return animation ? animation.keyframes[animation.keyframes.length - 1].time : 0;
}
