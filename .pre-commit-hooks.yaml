# pre-commit hooks shgen provides: add this repository to a project's .pre-commit-config.yaml
# and `shgen check` fails the commit when a checked-in header has drifted from its config.
- id: shgen-check
  name: shgen check
  description: Regenerate every output of shgen.toml in memory and fail on any byte that differs.
  entry: shgen check
  language: python
  pass_filenames: false
  files: (shgen\.toml|pyproject\.toml|\.(exr|hdr|png|jpe?g|tiff?|json|glsl|glslinc|frag|vert|comp|fs|vs|fsh|vsh|hlsl|hlsli|fx|fxh|cginc|metal|h|hpp|inc|wgsl))$
