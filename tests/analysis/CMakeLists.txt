# Step metrics (host/analysis): closed forms.
lazo_test(analysis_test step_metrics_test.cpp LIBS lazo_analysis)
