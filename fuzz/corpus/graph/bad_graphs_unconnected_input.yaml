clock: {base_period: 0.01, duration: 1}
blocks:
  robot:
    type: plant.unicycle
