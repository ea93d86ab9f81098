clock: {base_period: 0.01, duration: 1}
blocks: {c: {type: sources.constant}}
---
blocks: {d: {type: no.such_type}}
