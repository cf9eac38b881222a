$schema: "https://json-schema.org/draft/2020-12/schema"
title: panelsim reproduction workflow configuration
description: >
  Named sweep blocks (the product of the value lists within a block, the union across blocks) and
  the numerical settings shared by every case. Ranges agree with panelsim.params.RANGES (a test
  keeps them in agreement); every case is also built as a panelsim.SwimmerCase before any job runs.
type: object
additionalProperties: false
required: [sweeps]
properties:
  preset:
    type: string
    default: full
    description: "'full' (the config as written) or the name of an entry of presets (e.g. quick)"
  results_dir:
    type: string
    minLength: 1
    default: results
    description: folder for cases/, logs/, benchmarks/, sweep.nc, scaling.nc, normalised.nc
  numerics:
    $ref: "#/$defs/numerics"
    default: {}
  sweeps:
    $ref: "#/$defs/sweeps"
  presets:
    type: object
    description: named overrides selected with --config preset=NAME
    additionalProperties:
      $ref: "#/$defs/preset"
    default: {}

$defs:
  values_Li:
    type: array
    minItems: 1
    uniqueItems: true
    description: Lighthill numbers Li = C_D S_wp
    items: {type: number, exclusiveMinimum: 0}
  values_A_star:
    type: array
    minItems: 1
    uniqueItems: true
    description: peak-to-peak trailing-edge amplitude / chord
    items: {type: number, exclusiveMinimum: 0, exclusiveMaximum: 2}
  values_DC:
    type: array
    minItems: 1
    uniqueItems: true
    description: duty cycle T_burst / T_cycle
    items: {type: number, exclusiveMinimum: 0, maximum: 1}
  values_f:
    type: array
    minItems: 1
    uniqueItems: true
    description: pitching frequency in the burst, Hz
    items: {type: number, exclusiveMinimum: 0}
  values_N:
    type: array
    minItems: 1
    uniqueItems: true
    description: body panels (even integers >= 8)
    items: {type: integer, minimum: 8, multipleOf: 2}
  values_N_step:
    type: array
    minItems: 1
    uniqueItems: true
    description: time steps per burst period
    items: {type: integer, minimum: 8, maximum: 100000}

  block:
    type: object
    additionalProperties: false
    required: [Li, A_star, DC, f]
    description: one sweep block; N and N_step default to numerics.N and numerics.N_step
    properties:
      description: {type: string}
      Li: {$ref: "#/$defs/values_Li"}
      A_star: {$ref: "#/$defs/values_A_star"}
      DC: {$ref: "#/$defs/values_DC"}
      f: {$ref: "#/$defs/values_f"}
      N: {$ref: "#/$defs/values_N"}
      N_step: {$ref: "#/$defs/values_N_step"}

  sweeps:
    type: object
    minProperties: 1
    description: named sweep blocks
    additionalProperties: {$ref: "#/$defs/block"}

  numerics:
    type: object
    additionalProperties: false
    description: numerical settings shared by every case (panelsim.SwimmerCase arguments)
    properties:
      N:
        type: integer
        minimum: 8
        multipleOf: 2
        default: 150
        description: body panels (even); also the reference resolution of the fits
      N_step:
        type: integer
        minimum: 8
        maximum: 100000
        default: 150
        description: time steps per burst period; also the reference resolution of the fits
      tolerance:
        type: number
        exclusiveMinimum: 0
        exclusiveMaximum: 1
        default: 1.0e-4
        description: steady state when |C_T,net| of a cycle < tolerance (seed 1e-4)
      max_cycles:
        type: integer
        minimum: 1
        maximum: 100000
        default: 400
        description: cycle limit; a case that reaches it is kept with converged = 0
      steady_cycles:
        type: integer
        minimum: 1
        maximum: 100
        default: 2
        description: consecutive cycles that must meet the tolerance (means over them)
      min_cycles:
        type: integer
        minimum: 1
        maximum: 100000
        default: 3
        description: cycles before steady state may be declared (start-up transient)
      u0:
        description: "start policy: initial speed in m/s (seed 0.1) or 'scaling' (estimate of the final speed)"
        default: 0.1
        oneOf:
          - {type: number, exclusiveMinimum: 0}
          - {type: string, enum: [scaling]}
      wake_method:
        type: string
        enum: [fast, direct]
        default: fast
        description: "'fast' (treecode + frozen far wake) or 'direct' (O(N_w^2) rollup)"
      freeze_distance:
        type: number
        exclusiveMinimum: 0
        default: 30.0
        description: far-wake elements beyond this many chords from the TE stop rolling up
      delta:
        type: number
        exclusiveMinimum: 0
        maximum: 1
        default: 0.06
        description: Krasny core size / chord (seed 0.06)
      te_panel_factor:
        type: number
        exclusiveMinimum: 0
        maximum: 10
        default: 0.4
        description: trailing-edge panel length / (|U| dt) (seed 0.4)
      collocation_inset:
        type: number
        minimum: 0
        exclusiveMaximum: 1
        default: 0.15
        description: collocation inset / local half-thickness (seed 0.15)
      rollup:
        type: boolean
        default: true
        description: free wake rollup (false = planar wake)

  preset:
    type: object
    additionalProperties: false
    description: a preset replaces results_dir and sweeps and merges numerics key by key
    properties:
      description: {type: string}
      results_dir: {type: string, minLength: 1}
      numerics:
        $ref: "#/$defs/numerics_override"
      sweeps: {$ref: "#/$defs/sweeps"}

  numerics_override:
    description: like numerics, without defaults (only what the preset changes)
    type: object
    additionalProperties: false
    properties:
      N: {type: integer, minimum: 8, multipleOf: 2}
      N_step: {type: integer, minimum: 8, maximum: 100000}
      tolerance: {type: number, exclusiveMinimum: 0, exclusiveMaximum: 1}
      max_cycles: {type: integer, minimum: 1, maximum: 100000}
      steady_cycles: {type: integer, minimum: 1, maximum: 100}
      min_cycles: {type: integer, minimum: 1, maximum: 100000}
      u0:
        oneOf:
          - {type: number, exclusiveMinimum: 0}
          - {type: string, enum: [scaling]}
      wake_method: {type: string, enum: [fast, direct]}
      freeze_distance: {type: number, exclusiveMinimum: 0}
      delta: {type: number, exclusiveMinimum: 0, maximum: 1}
      te_panel_factor: {type: number, exclusiveMinimum: 0, maximum: 10}
      collocation_inset: {type: number, minimum: 0, exclusiveMaximum: 1}
      rollup: {type: boolean}
