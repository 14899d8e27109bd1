# The GoogleTest suite's `stream` tier (tests/CMakeLists.txt): exact test names, Suite.Name, no patterns. A test
# belongs here when it runs streams of grains through both engines or checks an engine against brute force
# (seconds to minutes each; under ASan half of the sanitizer stage's time), and the shorter tests of the same code
# keep it covered in every build. Every name must be one of the suite's (tests/check_stream_tests.cmake).
set(DEDSTREAM_STREAM_TESTS
    # The fast engine against the reference engine on whole streams.
    FastEngine.CollidedFractionsAgreeWithTheReferenceEngineWithinSpecTolerance
    FastEngine.HertzMindlinCollidedFractionsAgreeWithTheReferenceEngineWithinSpecTolerance
    FastEngine.PolydisperseCollidedFractionsAgreeWithTheReferenceEngine
    FastEngine.EarlyContactsCoincideWithTheReferenceEngine
    FastEngineGas.StreamInTheJetsAgreesWithTheReferenceEngine
    FastEngineGas.ContactFreeGrainsFollowTheReferenceEnginesPath
    AnnularNozzle.BothEnginesRunItAndAgree
    StreamReport.FastAndReferenceEnginesAgreeOnTheWorkPlane
    StreamReport.WithoutContactsGrainsPassThroughEachOther
    Substrate.FastEngineAgreesWithTheReferenceEngineOnAReboundingSubstrate
    Substrate.FastEngineHasTheReferenceEnginesImpactsOnASparseStream
    Substrate.FastEngineHasTheReferenceEnginesImpactsInTheJets  # (not in the dev preset's old list: 62 s under ASan)
    DensitySampler.BothEnginesGiveTheSameStreamDensity
    CostEstimate.ContactWorkIsEstimatedWithinAFactorOfTwo
    # Brute force: every contact found, every overlap listed, every touch bound a lower bound.
    FastEngineGas.NoContactIsMissedInAField
    FastEngineGas.NoContactIsMissedInAFastUniformGasOverMixedSizes
    FastEngineGas.NoContactIsMissedInTheJets
    FastEngineGas.NoContactIsMissedInUniformGas
    TimeStepper.NeighbourListFindsExactlyTheOverlapsThatBruteForceFinds
    FreeFlight.EarliestTouchWithAccelerationBoundIsALowerBoundForAdversarialAccelerations
    # The reference engine's determinism repeat and stream statistics.
    ReferenceEngine.SameSeedGivesTheSameContactsBitForBit
    ReferenceEngine.InsertionNeverCreatesAContact
    ReferenceEngine.EveryGrainEntersAndLeaves
    ReferenceEngine.CollidedFractionCountsDistinctGrainsWithContactsAboveEachStandoff
    ReferenceEngine.ContactsHappenAroundTheFocusWithoutDispersion
    ReferenceEngine.RunsInEveryValidConfiguration
    DensitySampler.WithoutContactsBothEnginesGiveTheSameSamples
    # Whole runs checked against a brute-force rendering, a closed form over a stream or a serial run (the
    # sanitizer stage's longest after the list above: 5-11 s each under ASan; their pieces have unit tests).
    Camera.WidthsMatchABruteForceRenderingOfTheSamePaths
    # The jackknives against measuring without each group, and over independent seeds; the engine's pieces under
    # drag against the reference rows (4-11 s each under ASan, 39 s together; their unit-tier siblings: the
    # thread-count, few-grains and formula tests, UnderDragTheEnginePiecesGiveTheReferenceRowsInTheJets).
    LaserJackknife.LeaveOneGroupOutMatchesTheMeasureWithoutTheGroup
    LaserJackknife.StandardErrorMatchesTheSpreadOverSeeds
    CameraJackknife.LeaveOneGroupOutRowsMatchRenderingTheOtherGroupsAlone
    CameraJackknife.StandardErrorMatchesTheSpreadOverSeeds
    Trajectories.UnderDragTheEnginePiecesGiveTheReferenceRowsInAUniformGas
    # The drag variants (gas.integrator, gas.jets_table_um): whole runs, and tables of 10^6-10^7 nodes (2-8 s
    # each, 0.3 GB; TabulatedJets.KinksAndTheOutsideAreExact and the DOP853 tests against scipy stay in every build).
    TabulatedJets.VariantsFollowTheDefaultOnAShortStream
    TabulatedJets.PathsInTheJetsAgreeWithScipy
    TabulatedJets.InterpolationErrorIsBelowTheStepTolerance
    LaserAttenuation.EnergyBalanceClosesInADivergingBeam
    LaserAttenuation.EnergyBalanceClosesWithinOnePartInAThousand
    Trajectories.UnderDragTheKeptCrossingsAreTheSearchedOnes
    Trajectories.CrossingsUnderStokesDragAreTheClosedFormsRoots
    Trajectories.CrossingsOfAContactFreeStreamAreTheParabolasIntersections
    Substrate.TheMeltPoolCatchesTheGrainsInsideItAndTheOthersRebound
    StreamReport.SteadyStateUsesOnlyTheWindowsGrains
    Slabs.UnderGasDragAgreesWithTheSerialRun
    # Every result against the recorded digests: bit identity is the release build's (36 s under ASan).
    GoldenOutputs.EveryResultIsBitIdenticalToTheRecordedOne)

# Of the stream tier, the long validations: run on demand (`ctest --preset validation`), not by the release preset
# that the README's test command and CI use. Every one's code stays covered there by shorter tests of the same
# kind (under the jets: FastEngineGas.ContactFreeGrainsFollowTheReferenceEnginesPath, the brute-force checks that
# no contact is missed, Substrate.FastEngineHasTheReferenceEnginesImpactsInTheJets).
set(DEDSTREAM_VALIDATION_TESTS
    # The fast engine against the reference engine on a stream in the jets, contacts and all (47 s: the reference
    # engine steps 250 grains through the jets; fewer make its d86 and flux quantiles too coarse for the paired test).
    FastEngineGas.StreamInTheJetsAgreesWithTheReferenceEngine)
