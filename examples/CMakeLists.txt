# Examples are graphs and scripts; nothing to compile yet.
