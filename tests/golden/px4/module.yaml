module_name: anfis_att_control
parameters:
  - group: ANFIS attitude control
    definitions:
      ANFIS_IN_SCALE:
        description:
          short: Attitude error scale
          long: Multiplies the attitude error (rad) before the model.
        type: float
        default: 1.0
        min: 0.0
        max: 10.0
        decimal: 3
      ANFIS_RATE_SCALE:
        description:
          short: Error derivative scale
          long: Multiplies the error derivative (rad/s) before the model.
        type: float
        default: 1.0
        min: 0.0
        max: 10.0
        decimal: 3
      ANFIS_OUT_GAIN:
        description:
          short: Output gain
          long: Multiplies the normalized torque.
        type: float
        default: 1.0
        min: 0.0
        max: 2.0
        decimal: 3
      ANFIS_CLAMP:
        description:
          short: Output clamp
          long: Largest magnitude of the normalized torque command.
        type: float
        default: 1.0
        min: 0.0
        max: 1.0
        decimal: 3
      ANFIS_TMAX_RP:
        description:
          short: Roll/pitch full-scale torque
          long: Roll and pitch torque (N m) that maps to 1; default 2*l*C_T*w_max^2 of the model's airframe.
        type: float
        default: 2.0916
        unit: Nm
        min: 0.0001
        decimal: 4
      ANFIS_TMAX_Y:
        description:
          short: Yaw full-scale torque
          long: Yaw torque (N m) that maps to 1; default 2*C_D*w_max^2 of the model's airframe.
        type: float
        default: 1.1608
        unit: Nm
        min: 0.0001
        decimal: 4
      ANFIS_DMODE:
        description:
          short: Derivative input
          long: What the model's second input is.
        type: enum
        values:
          0: Filtered error derivative (as trained)
          1: Negative body rate
        default: 0