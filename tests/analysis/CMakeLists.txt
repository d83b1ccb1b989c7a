# Step metrics (host/analysis): closed forms. The one edge engine: its figures against
# closed-form steps, and every report that prints edges fed the same samples (sim, hil,
# hil --versus, monitor, compare, the dashboard's session).
lazo_test(analysis_tests step_metrics_test.cpp edges_test.cpp LIBS lazo_analysis lazo_dashboard)
