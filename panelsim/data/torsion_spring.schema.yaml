$schema: "https://json-schema.org/draft/2020-12/schema"
description: >-
  the torsion-spring example study's config (studies/torsion_spring.yaml; issue 22 example 1):
  a towed foil heaving at its leading edge, pitched only through a torsional spring there, swept
  over the stiffness K* = K/(rho U^2 c^2)
type: object
required: [study, torsion_spring]
properties:
  study: {const: torsion_spring}
  torsion_spring:
    type: object
    additionalProperties: false
    required: [k, heave, K_star, N, N_step, n_cycles]
    properties:
      results_dir: {type: string, minLength: 1, default: results/torsion_spring}
      figures_dir: {type: string, minLength: 1, default: figures/torsion_spring}
      dpi: {type: integer, minimum: 50, maximum: 1200, default: 200}
      k: {type: number, exclusiveMinimum: 0, maximum: 100, description: "reduced frequency f c / U"}
      heave: {type: number, exclusiveMinimum: 0, maximum: 1, description: "heave amplitude h0 / c"}
      pivot: {type: number, minimum: 0, maximum: 1, default: 0.0,
              description: "spring (and heave) at x_p / c from the LE"}
      section: {type: string, default: teardrop,
                description: "teardrop (b/c = thickness), vandevooren or nacaMPTT (then thickness unused)"}
      thickness: {type: number, exclusiveMinimum: 0, maximum: 0.5, default: 0.02}
      K_star:
        type: array
        minItems: 1
        items: {type: number, exclusiveMinimum: 0, maximum: 1.0e+6}
      I_star: {type: number, minimum: 0, maximum: 1.0e+3, default: 0.0,
               description: "pitch inertia about the pivot I / (rho c^4)"}
      D_star: {type: number, minimum: 0, maximum: 1.0e+3, default: 0.0,
               description: "torsional damping D / (rho U c^3)"}
      U: {type: number, exclusiveMinimum: 0, maximum: 100, default: 0.1}
      chord: {type: number, exclusiveMinimum: 0, maximum: 100, default: 0.07}
      rho: {type: number, exclusiveMinimum: 0, maximum: 1.0e+5, default: 1000.0}
      rollup: {type: boolean, default: false,
               description: "free wake (true) or a wake convected with the free stream (false)"}
      N: {type: integer, minimum: 8, maximum: 4000, multipleOf: 2}
      N_step: {type: integer, minimum: 8, maximum: 100000}
      n_cycles: {type: integer, minimum: 1, maximum: 1000}
      theory_points: {type: integer, minimum: 10, maximum: 10000, default: 400,
                      description: "K* points of the linear theory's curves"}
