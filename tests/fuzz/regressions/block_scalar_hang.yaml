# UnclosedQuote (src/study/config_tree.cc) looped forever on the first line of
# a block scalar: every study with `description: >-` hung the loader.
study:
  name: hang
  description: >-
    A folded description

    over a blank line.
