>
  a block scalar as the whole document
