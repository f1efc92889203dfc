# The plot scripts (scripts/plot-campaign, scripts/quantity_labels.py on committed query
# output; scripts/accuracy_figures.py on points shaped like the accuracy campaigns'):
# labels, error bars, captions. Debian's python3 (matplotlib), GRANSWEEP_PYTHON3 from
# tests/chaos.
add_test(NAME PlotCampaignLabels
         COMMAND ${GRANSWEEP_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/test_plot_campaign.py -v)
set_tests_properties(PlotCampaignLabels PROPERTIES
                     ENVIRONMENT "PYTHONDONTWRITEBYTECODE=1;MPLCONFIGDIR=${CMAKE_CURRENT_BINARY_DIR}/mpl")
add_test(NAME PlotAccuracyFigures
         COMMAND ${GRANSWEEP_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/test_accuracy_figures.py -v)
set_tests_properties(PlotAccuracyFigures PROPERTIES
                     ENVIRONMENT "PYTHONDONTWRITEBYTECODE=1;MPLCONFIGDIR=${CMAKE_CURRENT_BINARY_DIR}/mpl")
