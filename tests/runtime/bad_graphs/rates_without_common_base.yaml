# Three periods with large prime denominators: their greatest common rate, 1/(p*q*r) s, overflows 64 bits.
clock: {duration: 1}
blocks:
  a: {type: sources.constant, sample_time: 1/10000019}
  b: {type: sources.constant, sample_time: 1/10000079}
  c: {type: sources.constant, sample_time: 1/10000103}
