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
    # The browser tests first of all (17 and 10 s; see below).
    Browser.DashboardSim 99
    Browser.DashboardPort 98
    HilStateFeedback.EveryCornerWithinTwentyFivePercentWithTwoLsbOfNoiseOverTenSeeds 33
    HilStateFeedback.RejectsLoadsAndOffsetsAtEveryCorner 20
    HilStateFeedback.SquareWaveUnderAHundredKiloOhmLoadSettlesEveryEdge 10
    HilStateFeedback.TheTablesNoisyFiguresAreTheWorstOfTheirSeeds 24
    DashboardServer.HeldAndTricklingSocketsDoNotStallThePage 21
    BenchLink.StepTestDesignTuneOnTheSimulatedUno 15
    hil_header_image 13
    DesignPlots.ModelAndDesignWritePngs 13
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
# The browser tests keep a core of their own (PROCESSORS, tests/browser): ctest starts such a test
# only when that many slots are free at once, which the short tests filling each freed slot never
# leave, so they ran alone at the end with the cores mostly idle (24 s). ctest starts the tests
# that others depend on first (the sketch builds, a fixture's setup), by COST among them: a
# dependency of function_lengths (DEPENDS orders only: function_lengths waits for them, whatever
# they return), the browser tests start first too, beside the sketch builds.
string(APPEND text "set_tests_properties(function_lengths PROPERTIES DEPENDS "
                   "\"Browser.DashboardSim;Browser.DashboardPort\")\n")
file(WRITE ${CMAKE_CURRENT_BINARY_DIR}/costs.cmake "${text}")
set_property(DIRECTORY PROPERTY TEST_INCLUDE_FILES ${CMAKE_CURRENT_BINARY_DIR}/costs.cmake)
