# The peer environment of rule peer_env_pysph, for `snakemake --use-conda`: a Python and a
# C compiler to build PySPH from source. The rule itself makes a separate venv under .peers/
# with `pip install pysph==<version>` in either case, so that the peer never shares packages
# with the study.
channels:
  - conda-forge
  - nodefaults
dependencies:
  - python >=3.11
  - cxx-compiler
  - pip
