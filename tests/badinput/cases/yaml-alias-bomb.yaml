# bad input: an alias bomb (10^10 nodes if expanded)
a: &a [x, x, x, x, x, x, x, x, x, x]
b: &b [*a, *a, *a, *a, *a, *a, *a, *a, *a, *a]
c: &c [*b, *b, *b, *b, *b, *b, *b, *b, *b, *b]
d: &d [*c, *c, *c, *c, *c, *c, *c, *c, *c, *c]
e: &e [*d, *d, *d, *d, *d, *d, *d, *d, *d, *d]
f: &f [*e, *e, *e, *e, *e, *e, *e, *e, *e, *e]
g: &g [*f, *f, *f, *f, *f, *f, *f, *f, *f, *f]
h: &h [*g, *g, *g, *g, *g, *g, *g, *g, *g, *g]
i: &i [*h, *h, *h, *h, *h, *h, *h, *h, *h, *h]
j: &j [*i, *i, *i, *i, *i, *i, *i, *i, *i, *i]
scene:
  experiment: slip_drive
  wheel: {type: ding}
  bed: {width: 0.2 m, length: 0.35 m, depth: 0.035 m, min_diameter: 8 mm, max_diameter: 16 mm, block_side: 0.05 m}
  drive: {forward_speed: 0.05 m/s, slip: 0.2, rest: 0.05 s, ramp: 0.05 s, hold: 0.2 s, window: 0.15 s, dt: 6e-5 s}
