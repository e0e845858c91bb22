# Table of contents of the book (Jupyter Book 1, sphinx-external-toc).
# Paths are relative to the repository top level, where the book is built.
# The chapters on the paper's sections carry its section numbers (2-5; its Section 1
# is the introduction, the root page) and those beyond the paper letters (A-E):
# book/_ext/sgbook.py shifts Sphinx's numbers.
format: jb-book
root: book/intro
parts:
  - caption: The paper, section by section
    numbered: true
    chapters:
      - file: book/statics
      - file: book/bifurcations
      - file: book/metric
      - file: book/example
  - caption: Beyond the paper
    numbered: true
    chapters:
      - file: book/replication
      - file: book/designer
      - file: book/simulation
      - file: book/fingers
      - file: book/palm
      - file: book/holding
  - caption: Back matter
    chapters:
      - file: book/nomenclature
      - file: book/api
      - file: book/figures
      - file: book/bibliography
