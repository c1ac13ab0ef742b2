// The baseline parameters of Han (2005), one row each: the only list of them. Every other list
// is generated from it: the fields of PhysicsParams (model.h), the ParamSpec table the scene
// reader, `carom law --list`, the fitter and the Python module read (baselineParamSpecs), the
// lookup by name (paramByName), the diagnosis candidates and the default free set of `carom fit`
// (baselineCandidates).
//
// CAROM_BASELINE_PARAM(id, default, unit, lo, hi, meaning, role...):
//   id       the field of PhysicsParams and the name of docs/conventions.md (`physics.params`)
//   default  the han2005 preset's value (Han Table 1; physicsPreset changes eps for `match`);
//            NAN selects the empirical law named in the role (.nanLaw)
//   lo, hi   the bounds a scene value must lie in, and the fitter's search range
//   role     designated fields of BaselineParam (model.h), in this order, each optional:
//            .candidateOrder (> 0: a diagnosis candidate, tried and listed in this order),
//            .fitByDefault (freed by `carom fit` without --params), .group (the impact rule it
//            belongs to), .nanLaw (Han's law a NaN value stands for), .fitStart (where a fit of
//            a parameter whose default is NaN starts)
// Every row's null value (DESIGN §7) is its default: the baseline is where a baseline
// parameter's change vanishes (ParamSpec::nullValue stays NaN).
// The order fixes the order of reports, listings and fitted parameter vectors.
CAROM_BASELINE_PARAM(mu_cloth, 0.069, "-", 0.0, 1.0, "ball-cloth sliding friction (Han Eq. 4)",
                     .candidateOrder = 1, .fitByDefault = true)
CAROM_BASELINE_PARAM(M_z, 3.82e-4, "N m", 0.0, 0.05, "cloth spin friction moment (Han Eq. 5)",
                     .candidateOrder = 3, .fitByDefault = true)
CAROM_BASELINE_PARAM(M_R, 3.8e-4, "N m", 0.0, 0.05, "rolling resistance moment (Han Eq. 8)",
                     .candidateOrder = 2, .fitByDefault = true)
CAROM_BASELINE_PARAM(e_ball, 0.98, "-", 0.0, 1.0, "ball-ball restitution (Han Eq. 10)",
                     .candidateOrder = 4, .fitByDefault = true)
CAROM_BASELINE_PARAM(eps, 0.00925, "m", 0.0, 0.03, "cushion contact height above the ball centre (Fig. 5)",
                     .candidateOrder = 5)
// gravity is known: not a candidate
CAROM_BASELINE_PARAM(g, 9.81, "m/s^2", 0.1, 100.0, "gravity")
// a fit of a rail constant starts from Han's Table 1 ranges, the values rail_constant also uses
CAROM_BASELINE_PARAM(e_rail, NAN, "-", 0.0, 1.0, "constant rail restitution (absent: Han Eq. 26)",
                     .candidateOrder = 6, .group = ImpactGroup::Cushion, .nanLaw = HanRailLaw::Eq26,
                     .fitStart = 0.75)
CAROM_BASELINE_PARAM(mu_rail, NAN, "-", 0.0, 2.0, "constant rail friction (absent: Han Eq. 27)",
                     .candidateOrder = 7, .group = ImpactGroup::Cushion, .nanLaw = HanRailLaw::Eq27,
                     .fitStart = 0.25)
// cue_mass and e_tip only change the strike, which a fit or a diagnosis fits itself
CAROM_BASELINE_PARAM(cue_mass, 0.54, "kg", 0.01, 10.0, "cue mass (cue-speed strikes)")
CAROM_BASELINE_PARAM(e_tip, 0.75, "-", 0.0, 1.0, "cue tip restitution (cue-speed strikes)")
