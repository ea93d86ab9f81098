# Parameters of the safety campaigns' family (b) (safety_exp2a_operator.yaml's params:): the first 66.5 m of Exp 2A's
# mission (lido_serpentine_segment.csv: every encounter but Obs3) for the tracker's reference and the mission
# monitor, in 150 s (the paper's CBF finishes it in about 95 s unhindered): about half a run's cost.
controller/tracker/reference.file: lido_serpentine_segment.csv
mission.reference: lido_serpentine_segment.csv
clock.duration: 150
