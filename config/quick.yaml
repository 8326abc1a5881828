# The study without its 128-across runs (the cells' third rung, the h = 1.3 dx check's and
# the media's resolution checks): the largest jobs of the full study. Merged over
# config.yaml: bash workflow/run.sh reproduce --configfile config/quick.yaml
cells:
  sph:
    resolutions: [32, 64]
    smoothing_check: {resolutions: [32, 64]}
media:
  check_resolutions: []
