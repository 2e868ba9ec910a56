0unit: grad
poses: []
