/*
 * gf_engine.h -- the FMI 2.0 layer as the engine of the FMI 3.0 layer.
 *
 * Included after fmi2Functions.h by fmi2_layer.c and fmi3_layer.c. In an FMI 3.0 build (GF_FMI2_ENGINE
 * defined) every fmi2* function of fmi2_layer.c is renamed gf2_fmi2* and declared here without export
 * attributes, so the binary exports only the fmi3* interface while both versions share one instance
 * machinery. (fmpy's copy of fmi2Functions.h ignores FMI2_FUNCTION_PREFIX, hence this header.) In an
 * FMI 2.0 build it does nothing.
 */
#ifndef GEARFMU_ENGINE_H
#define GEARFMU_ENGINE_H

#ifdef GF_FMI2_ENGINE
#undef fmi2GetTypesPlatform
#define fmi2GetTypesPlatform gf2_fmi2GetTypesPlatform
fmi2GetTypesPlatformTYPE gf2_fmi2GetTypesPlatform;
#undef fmi2GetVersion
#define fmi2GetVersion gf2_fmi2GetVersion
fmi2GetVersionTYPE gf2_fmi2GetVersion;
#undef fmi2SetDebugLogging
#define fmi2SetDebugLogging gf2_fmi2SetDebugLogging
fmi2SetDebugLoggingTYPE gf2_fmi2SetDebugLogging;
#undef fmi2Instantiate
#define fmi2Instantiate gf2_fmi2Instantiate
fmi2InstantiateTYPE gf2_fmi2Instantiate;
#undef fmi2FreeInstance
#define fmi2FreeInstance gf2_fmi2FreeInstance
fmi2FreeInstanceTYPE gf2_fmi2FreeInstance;
#undef fmi2SetupExperiment
#define fmi2SetupExperiment gf2_fmi2SetupExperiment
fmi2SetupExperimentTYPE gf2_fmi2SetupExperiment;
#undef fmi2EnterInitializationMode
#define fmi2EnterInitializationMode gf2_fmi2EnterInitializationMode
fmi2EnterInitializationModeTYPE gf2_fmi2EnterInitializationMode;
#undef fmi2ExitInitializationMode
#define fmi2ExitInitializationMode gf2_fmi2ExitInitializationMode
fmi2ExitInitializationModeTYPE gf2_fmi2ExitInitializationMode;
#undef fmi2Terminate
#define fmi2Terminate gf2_fmi2Terminate
fmi2TerminateTYPE gf2_fmi2Terminate;
#undef fmi2Reset
#define fmi2Reset gf2_fmi2Reset
fmi2ResetTYPE gf2_fmi2Reset;
#undef fmi2GetReal
#define fmi2GetReal gf2_fmi2GetReal
fmi2GetRealTYPE gf2_fmi2GetReal;
#undef fmi2GetInteger
#define fmi2GetInteger gf2_fmi2GetInteger
fmi2GetIntegerTYPE gf2_fmi2GetInteger;
#undef fmi2GetBoolean
#define fmi2GetBoolean gf2_fmi2GetBoolean
fmi2GetBooleanTYPE gf2_fmi2GetBoolean;
#undef fmi2GetString
#define fmi2GetString gf2_fmi2GetString
fmi2GetStringTYPE gf2_fmi2GetString;
#undef fmi2SetReal
#define fmi2SetReal gf2_fmi2SetReal
fmi2SetRealTYPE gf2_fmi2SetReal;
#undef fmi2SetInteger
#define fmi2SetInteger gf2_fmi2SetInteger
fmi2SetIntegerTYPE gf2_fmi2SetInteger;
#undef fmi2SetBoolean
#define fmi2SetBoolean gf2_fmi2SetBoolean
fmi2SetBooleanTYPE gf2_fmi2SetBoolean;
#undef fmi2SetString
#define fmi2SetString gf2_fmi2SetString
fmi2SetStringTYPE gf2_fmi2SetString;
#undef fmi2GetFMUstate
#define fmi2GetFMUstate gf2_fmi2GetFMUstate
fmi2GetFMUstateTYPE gf2_fmi2GetFMUstate;
#undef fmi2SetFMUstate
#define fmi2SetFMUstate gf2_fmi2SetFMUstate
fmi2SetFMUstateTYPE gf2_fmi2SetFMUstate;
#undef fmi2FreeFMUstate
#define fmi2FreeFMUstate gf2_fmi2FreeFMUstate
fmi2FreeFMUstateTYPE gf2_fmi2FreeFMUstate;
#undef fmi2SerializedFMUstateSize
#define fmi2SerializedFMUstateSize gf2_fmi2SerializedFMUstateSize
fmi2SerializedFMUstateSizeTYPE gf2_fmi2SerializedFMUstateSize;
#undef fmi2SerializeFMUstate
#define fmi2SerializeFMUstate gf2_fmi2SerializeFMUstate
fmi2SerializeFMUstateTYPE gf2_fmi2SerializeFMUstate;
#undef fmi2DeSerializeFMUstate
#define fmi2DeSerializeFMUstate gf2_fmi2DeSerializeFMUstate
fmi2DeSerializeFMUstateTYPE gf2_fmi2DeSerializeFMUstate;
#undef fmi2GetDirectionalDerivative
#define fmi2GetDirectionalDerivative gf2_fmi2GetDirectionalDerivative
fmi2GetDirectionalDerivativeTYPE gf2_fmi2GetDirectionalDerivative;
#undef fmi2SetRealInputDerivatives
#define fmi2SetRealInputDerivatives gf2_fmi2SetRealInputDerivatives
fmi2SetRealInputDerivativesTYPE gf2_fmi2SetRealInputDerivatives;
#undef fmi2GetRealOutputDerivatives
#define fmi2GetRealOutputDerivatives gf2_fmi2GetRealOutputDerivatives
fmi2GetRealOutputDerivativesTYPE gf2_fmi2GetRealOutputDerivatives;
#undef fmi2DoStep
#define fmi2DoStep gf2_fmi2DoStep
fmi2DoStepTYPE gf2_fmi2DoStep;
#undef fmi2CancelStep
#define fmi2CancelStep gf2_fmi2CancelStep
fmi2CancelStepTYPE gf2_fmi2CancelStep;
#undef fmi2GetStatus
#define fmi2GetStatus gf2_fmi2GetStatus
fmi2GetStatusTYPE gf2_fmi2GetStatus;
#undef fmi2GetRealStatus
#define fmi2GetRealStatus gf2_fmi2GetRealStatus
fmi2GetRealStatusTYPE gf2_fmi2GetRealStatus;
#undef fmi2GetIntegerStatus
#define fmi2GetIntegerStatus gf2_fmi2GetIntegerStatus
fmi2GetIntegerStatusTYPE gf2_fmi2GetIntegerStatus;
#undef fmi2GetBooleanStatus
#define fmi2GetBooleanStatus gf2_fmi2GetBooleanStatus
fmi2GetBooleanStatusTYPE gf2_fmi2GetBooleanStatus;
#undef fmi2GetStringStatus
#define fmi2GetStringStatus gf2_fmi2GetStringStatus
fmi2GetStringStatusTYPE gf2_fmi2GetStringStatus;
#endif /* GF_FMI2_ENGINE */

#endif /* GEARFMU_ENGINE_H */
