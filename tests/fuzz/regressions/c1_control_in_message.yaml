# A C1 control character (U+009B, CSI on some terminals) in a key went into
# the InputError text unescaped (src/core/errors.cc Escape): the message could
# drive the user's terminal. config_fuzzer.cc checks every rendered message.
study: {name: x, "bad\u009b[2J": 1}
