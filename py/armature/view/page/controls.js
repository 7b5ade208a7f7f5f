// The Customizer's controls: one slider and one numeric field per parameter, grouped by the .scad
// file's tabs (Scene, Joints), with each parameter's range, step, default and description; the pose
// file's presets in a list, "save" and "save as".
//
// A value is checked as a pose file's value is (py/armature/hierarchy/poses.py, joints.Parameter.check):
// a finite number within the slider's range; anything else is refused in one line, and nothing moves.

const NUMBER = /^[-+]?(?:\d+\.?\d*|\.\d+)(?:[eE][-+]?\d+)?$/;

// The value of raw for parameter p, or an Error whose message names the parameter and the value.
export function checkValue(p, raw) {
  let value;
  if (typeof raw === "number") value = raw;
  else if (typeof raw === "string" && NUMBER.test(raw.trim())) value = Number(raw.trim());
  else throw new Error(`${p.name} = ${JSON.stringify(raw)}: is not a number`);
  if (!Number.isFinite(value)) throw new Error(`${p.name} = ${raw}: is not a finite number`);
  if (p.minimum !== null && p.maximum !== null && !(p.minimum <= value && value <= p.maximum)) {
    throw new Error(`${p.name} = ${raw}: is outside the range of ${p.name}, [${p.minimum}, ${p.maximum}]`);
  }
  return value;
}

// A value as the OpenSCAD GUI writes it into a preset: the shortest text that reads back the same.
export function text(value) {
  return String(Number(value));
}

export class Controls {
  // parameters: the description's; onChange({name: value}) applies a change (it throws a refusal);
  // onRefuse(message) shows one.
  constructor(container, parameters, onChange, onRefuse) {
    this.parameters = parameters;
    this.onChange = onChange;
    this.onRefuse = onRefuse;
    this.rows = new Map();
    const tabs = [];
    for (const p of parameters) if (!tabs.includes(p.tab)) tabs.push(p.tab);
    for (const tab of tabs) {
      const group = document.createElement("details");
      group.open = true;
      group.className = "tab";
      group.dataset.tab = tab;
      const summary = document.createElement("summary");
      summary.textContent = tab;
      group.appendChild(summary);
      for (const p of parameters.filter((q) => q.tab === tab)) group.appendChild(this.row(p));
      container.appendChild(group);
    }
  }

  row(p) {
    const row = document.createElement("div");
    row.className = "parameter";
    row.dataset.name = p.name;
    row.title = p.description;
    const label = document.createElement("label");
    label.className = "name";
    label.textContent = p.name;
    label.htmlFor = `field-${p.name}`;
    const note = document.createElement("div");
    note.className = "description";
    note.textContent = p.description;
    const slider = document.createElement("input");
    slider.type = "range";
    slider.className = "slider";
    slider.name = p.name;
    slider.setAttribute("aria-label", p.name);
    const field = document.createElement("input");
    field.type = "number";
    field.className = "field";
    field.id = `field-${p.name}`;
    field.step = "any";
    if (p.minimum !== null) {
      for (const el of [slider, field]) {
        el.min = String(p.minimum);
        el.max = String(p.maximum);
      }
      slider.step = String(p.step);
    } else {
      slider.hidden = true;
    }
    slider.addEventListener("input", () => this.change(p, slider.value, field));
    field.addEventListener("change", () => this.change(p, field.value, field));
    field.addEventListener("keydown", (event) => {
      if (event.key === "Enter") this.change(p, field.value, field);
    });
    const range = document.createElement("div");
    range.className = "range";
    range.textContent = p.minimum !== null ? `${p.minimum} … ${p.maximum}, step ${p.step}, default ${p.default}` : `default ${p.default}`;
    row.append(label, field, slider, note, range);
    this.rows.set(p.name, { slider, field });
    return row;
  }

  change(p, raw, field) {
    try {
      this.onChange({ [p.name]: raw });
    } catch (error) {
      field.value = field.dataset.value ?? "";
      field.classList.add("refused");
      setTimeout(() => field.classList.remove("refused"), 1200);
      this.onRefuse(error.message);
    }
  }

  // Show the pose's values (the sliders follow a preset, an animation, window.armature.setPose).
  show(pose) {
    for (const [name, { slider, field }] of this.rows) {
      if (!(name in pose)) continue;
      slider.value = String(pose[name]);
      const shown = text(Math.round(pose[name] * 1e6) / 1e6);
      field.dataset.value = shown;
      if (document.activeElement !== field || field.value !== shown) field.value = shown;
    }
  }
}

// The presets: the pose file's parameter sets in a list, "save" over the one picked, "save as" a name.
export class Presets {
  constructor(elements, onPick, onSave) {
    this.el = elements;
    this.onPick = onPick;
    this.onSave = onSave;
    this.el.choice.addEventListener("change", () => {
      if (this.el.choice.value) this.onPick(this.el.choice.value);
      this.update();
    });
    if (onSave) {
      this.el.save.addEventListener("click", () => this.el.choice.value && this.onSave(this.el.choice.value, false));
      this.el.saveAs.addEventListener("click", () => this.onSave(this.el.name.value.trim(), true));
    } else {
      for (const el of [this.el.save, this.el.saveAs, this.el.name]) el.hidden = true;
    }
  }

  // sets: name -> pose; keep: the name to leave picked.
  list(sets, keep) {
    const choice = this.el.choice;
    choice.replaceChildren(new Option("design default values", ""));
    for (const name of Object.keys(sets)) choice.add(new Option(name, name));
    choice.value = keep && keep in sets ? keep : "";
    this.update();
  }

  update() {
    this.el.save.disabled = !this.el.choice.value;
  }
}
