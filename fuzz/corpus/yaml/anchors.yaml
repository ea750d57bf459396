a: &x [1, 2]
b: *x
c: {d: [e, {f: g}]}
