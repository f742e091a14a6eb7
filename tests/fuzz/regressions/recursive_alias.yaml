# Recursive aliases: yaml-cpp shares the aliased node with itself, so the
# conversion to ConfigNode would recurse forever without the depth bound of
# src/study/config_tree.cc (an InputError "nesting deeper than 64 levels").
# Also the canary for leak detection in scripts/fuzz.sh: no leak may follow.
study: &s {name: x, self: *s}
model: &m [*m, {a: *m}]
