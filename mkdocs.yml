# The docs/ site: `make docs` builds it strictly (make test runs it), and
# `.venv/bin/mkdocs serve` shows it while you edit. See docs/make.md.
site_name: Armature
site_description: Articulated models in OpenSCAD and build123d, posed from one pose file, compared surface against surface.
docs_dir: docs
# Relative links only: the pages read the same on GitHub and on the site.
use_directory_urls: false

theme:
  name: material
  features:
    - navigation.sections
    - content.code.copy

# With `mkdocs build --strict` each of these warnings fails the build: a link
# to a page or file docs/ does not have, a link to a heading a page does not
# have, an absolute link, a link MkDocs cannot read, a page left out of the
# nav below (add every new page to it).
validation:
  links:
    not_found: warn
    anchors: warn
    absolute_links: warn
    unrecognized_links: warn
  nav:
    omitted_files: warn
    not_found: warn
    absolute_links: warn

markdown_extensions:
  - toc:
      permalink: true
      # GitHub's heading anchors (lower case, punctuation dropped, spaces to
      # hyphens), so `page.md#heading` works on GitHub and here alike.
      slugify: !!python/object/apply:pymdownx.slugs.slugify
        kwds:
          case: lower
  - tables
  - attr_list
  - pymdownx.highlight
  - pymdownx.superfences:
      # docs/architecture.md's pictures: Mermaid diagrams, drawn by the Material theme (and by GitHub)
      custom_fences:
        - name: mermaid
          class: mermaid
          format: !!python/name:pymdownx.superfences.fence_code_format

# tools/mkdocs_live.py: every model's page as `armature view --static` writes it, into live/ of the site
hooks:
  - tools/mkdocs_live.py

nav:
  - Home: index.md
  - Editing poses in the GUI: gui.md
  - Colours and the GUI view: colours.md
  - The models: models.md
  - Adding a model: new-model.md
  - Exports and formats: exports.md
  - "FreeCAD: the STEP": freecad.md
  - "FreeCAD: the parametric document": freecad-document.md
  - URDF and robot tools: urdf.md
  - "Simulation: MuJoCo and Pinocchio": simulation.md
  - Animation: animation.md
  - "The browser page: pose it live": view.md
  - The comparison and its report: comparison.md
  - Engines and speed: engines.md
  - The commands: commands.md
  - "make: targets, variables, the CI": make.md
  - Architecture: architecture.md
  - Live models:
      - Robot arm: live/robot_arm.md
      - Car: live/car.md
      - Humanoid: live/humanoid.md
      - Tray: live/tray.md
      - Solar system: live/solar_system.md
      - Traffic: live/traffic.md
      - Crowd: live/crowd.md
      - Hotel: live/hotel.md
      - Desk lamp: live/desk_lamp.md
