# F/T payload calibration (report section 4.3), sensor frame {s} = 'ft_sensor'.
# raw reading (hand on sensor) = m g_s + f_off, c x (m g_s) + tau_off for a still hand without contact.
sensor_frame: ft_sensor
mass_kg: 0.6847887488
com_m: [0.003199525392, 0.00279999687, 0.1120022028]
force_offset_N: [-6.680685918, -0.004644976279, 0.002639787628]
torque_offset_Nm: [0.0008690670022, -0.7488582568, 0.0188720126]
mass_std_kg: 2.528130747e-05
com_std_m: [6.313671566e-07, 6.275205489e-07, 4.195126636e-06]
force_offset_std_N: [0.0001366964622, 0.0001710833631, 0.0003786973412]
torque_offset_std_Nm: [4.032546483e-06, 4.429842993e-06, 2.166039874e-06]
residual_rms_N: 0.001845599721
residual_rms_Nm: 2.473746866e-05
rank: 10
condition_number: 12.66166519
poses: 60
offset_mass_equivalent_kg: 0.6810079566
source: "simulation seed 1"
