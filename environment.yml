# Conda environment for the springgrasp replication.
#   conda env create -f environment.yml && conda activate springgrasp
# Everything except Python itself comes from PyPI, pinned by requirements-lock.txt.
# The lock includes JupyterLab (live notebooks: bash tools/lab.sh) and Playwright (tools/check_live.py).
# The book additionally needs npm for the offline assets (bash tools/fetch_assets.sh).
name: springgrasp
channels:
  - conda-forge
dependencies:
  - python=3.11
  - pip
  - pip:
      - -r requirements-lock.txt
      # springgrasp itself, editable; its dependencies are already pinned above.
      - -e .
