target_sources(flexmech PRIVATE GeneralizedAlphaStepper.cpp IntegratorSettings.cpp ProgressBar.cpp SimulationRunner.cpp VtkSeriesWriter.cpp
                               PolylineDecorations.cpp)
