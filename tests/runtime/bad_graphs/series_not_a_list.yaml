clock: {base_period: 0.01, duration: 1}
blocks:
  c: {type: sources.constant}
plots:
  - file: c.png
    panels:
      - title: c
        series: {k: 1}
