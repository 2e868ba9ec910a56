mass_kg: [0.7
