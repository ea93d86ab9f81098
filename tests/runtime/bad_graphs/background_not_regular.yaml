clock: {base_period: 0.01, duration: 1}
blocks:
  c: {type: sources.constant, params: {value: [0, 0]}}
plots:
  - file: c.png
    panels:
      - xy: true
        background: /dev/zero
        series: [{x: "c.y[0]", y: "c.y[1]"}]
