base: ''
blocks: {c: {type: sources.constant}}
