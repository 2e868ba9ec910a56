mass_kg: 0.7
com_m: [0, 0]
force_offset_N: [0, 0, 0]
torque_offset_Nm: [0, 0, 0]
rank: 12
