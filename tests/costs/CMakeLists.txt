# ctest starts the tests it measured longest first (Testing/Temporary/CTestCostData.txt, which
# each run writes). A fresh tree has no such figures, and ctest ran its tests in the order they
# are declared: a long one declared late (the browser's, the doctor's) could run alone at the end
# while the other cores idled. These are the seconds the longest took (`ctest -j4` on 2 cores,
# docs/build.md), as their COST for that first run; ctest's own figures replace them from the
# second on. A name that is no longer a test is ignored by ctest: keep this list to the tests it
# names.
#
# This directory is the last one tests/CMakeLists.txt adds: its CTestTestfile.cmake, which
# includes the file written here, is read after every test was added (the GoogleTest cases too,
# which gtest_discover_tests adds when ctest reads its directory).
set(costs
    HilStateFeedback.EveryCornerWithinTwentyFivePercentWithTwoLsbOfNoiseOverTenSeeds 33
    HilStateFeedback.RejectsLoadsAndOffsetsAtEveryCorner 20
    HilStateFeedback.SquareWaveUnderAHundredKiloOhmLoadSettlesEveryEdge 10
    HilStateFeedback.TheTablesNoisyFiguresAreTheWorstOfTheirSeeds 24
    DashboardServer.HeldAndTricklingSocketsDoNotStallThePage 21
    Browser.DashboardSim 17
    BenchLink.StepTestDesignTuneOnTheSimulatedUno 15
    hil_header_image 13
    DesignPlots.ModelAndDesignWritePngs 13
    Browser.DashboardPort 10
    arduino_sketch_compiles 9
    BoardCommands.StepTestWaitsForStillnessOnASlowLadder 8
    DesignCommand.ThePredictionTakesDisturbancesAndNamesThem 7
    BenchLink.TunedSettingsSurviveTheNextOpenSavedOnesAPowerCycle 7
    arduino_readme_commands 7
    ControlCommand.StateFeedbackTextCornersAndPlot 6
    BoardCommands.TuneWithoutSaveSaysWhatUndoesIt 6
    fuzz.hex_loader 6
    BoardCommands.TuneWithAStateFeedbackRecordLeavesTheSavedPi 6
    Sketches.ADelay100LoopDriftsByItsLoopsOwnWork 6
    BoardCommands.DoctorAllWellOnTheSimulatedBoard 6
    OutputRace.NoTemporarySwappedForALinkRedirectsAnOutput 5
    BenchLink.AResetInTheMiddleOfASaveKeepsTheLastGoodSettings 5
    HilCommand.DesignSettingsRunTheSameInSimavrAndHostNativeAndAreNamed 5
    DesignCommand.EmitHeader 5
    DesignCommand.ADesignWithoutARecordSaysWhy 5
    DesignCommand.MonteCarloReportsShares 5
    DesignHeader.RefusesWhatTheFirmwareCannotRun 5
    DesignCommand.SearchesThePiOnTheExperimentTheFirmwareAgrees 5
    DesignCommand.UnmeetableAndBadInput 5
    BoardCommands.MonitorKeepsEveryLineThroughGarbageAndReset 5)
set(text "")
while(costs)
  list(POP_FRONT costs name seconds)
  string(APPEND text "set_tests_properties([=[${name}]=] PROPERTIES COST ${seconds})\n")
endwhile()
file(WRITE ${CMAKE_CURRENT_BINARY_DIR}/costs.cmake "${text}")
set_property(DIRECTORY PROPERTY TEST_INCLUDE_FILES ${CMAKE_CURRENT_BINARY_DIR}/costs.cmake)
