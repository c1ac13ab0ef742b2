// Every registered law, in a fixed order. Adding a law: one .cpp in this folder defining
// `extern const Law <id>` inside namespace carom::laws, plus one line here. han2005 and
// han2005_ball are the default cushion and ball-ball laws (defaultLaw in law.h).
CAROM_LAW(table_slope)
CAROM_LAW(air_drag)
CAROM_LAW(rolling_resistance_speed)
CAROM_LAW(spin_decay_linear)
CAROM_LAW(han2005)
CAROM_LAW(rail_constant)
CAROM_LAW(rail_quadratic)
CAROM_LAW(rail_formula)
CAROM_LAW(mathavan2010)
CAROM_LAW(han2005_ball)
CAROM_LAW(ball_friction_constant)
CAROM_LAW(ball_friction_alciatore)
CAROM_LAW(cue_squirt)
CAROM_LAW(bed_dip)
CAROM_LAW(formula)
