// The page's calls to the kit's server (armature view; a static folder has none). Each write carries
// the token of the page the server served (the X-Armature-Token header); a refusal comes back as a 4xx
// with {"error": one line}, thrown here as an Error with that line.
//
// Every call goes through post(): save() writes a preset, reach() asks for a dragged part's chain solved.

export class Api {
  constructor(token) {
    this.token = token;
  }

  async post(path, body) {
    const response = await fetch(path, {
      method: "POST",
      headers: { "Content-Type": "application/json", "X-Armature-Token": this.token },
      body: JSON.stringify(body),
    });
    let answer = null;
    try {
      answer = await response.json();
    } catch {
      answer = null;
    }
    if (!response.ok) {
      throw new Error((answer && answer.error) || `the server answered ${response.status} ${response.statusText}`);
    }
    return answer;
  }

  // Save a parameter set: {name, values: {parameter: text}, replace, base: the set as the page read it
  // (null for a new one)}. Answers {sets, raw}: the file's sets as they are now.
  save(request) {
    return this.post("api/save", request);
  }

  // Solve a node's chain for a target: {node, to: [x, y, z] mm, pose: the page's pose}. Answers {reached,
  // node, target, point, residual (mm), pose, changed} (and message, out of reach); a bad request throws.
  reach(request) {
    return this.post("api/reach", request);
  }
}
