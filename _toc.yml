# Table of contents of the book (Jupyter Book 1, sphinx-external-toc).
# Paths are relative to the repository top level, where the book is built.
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
      - file: book/fingers
  - caption: Beyond the paper
    chapters:
      - file: book/replication
      - file: book/designer
      - file: book/simulation
      - file: book/palm
      - file: book/holding
  - caption: Back matter
    chapters:
      - file: book/nomenclature
      - file: book/bibliography
