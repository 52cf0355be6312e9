-- SpurGearMesh as a Model Exchange FMU under OMSimulator's own solver (CVODE), against the CS FMU's values.
-- By hand, where OMSimulator is built (../shared/tools/build_fmi_tools.sh builds it):
--   gearfmu build SpurGearMesh --interface me -o .   # SpurGearMesh.fmu (Model Exchange) into this folder
--   OMSimulator omsimulator_model_exchange.lua
-- writes oms_model_exchange.csv over ten forcing periods and prints x and v at the end (the CS FMU and fmpy's
-- CVode give x = 0.435544684874, v = -0.197046370205 there). The result file records x and v only: OMSimulator
-- refuses to record a NaN ("getReal returned NAN", and then writes no rows), and the variables only
-- Co-Simulation computes read NaN under Model Exchange.
oms_setTempDirectory("./tmp")
oms_newModel("m")
oms_addSystem("m.root", oms_system_sc)
oms_addSubModel("m.root.mesh", "SpurGearMesh.fmu")
oms_setResultFile("m", "oms_model_exchange.csv")
oms_removeSignalsFromResults("m.root.mesh", ".*")
oms_addSignalsToResults("m.root.mesh", "m.root.mesh.(x|v)")
oms_setStopTime("m", 20 * math.pi)
oms_setTolerance("m.root", 1e-10)
oms_instantiate("m")
oms_initialize("m")
oms_simulate("m")
print("x = " .. oms_getReal("m.root.mesh.x") .. ", v = " .. oms_getReal("m.root.mesh.v"))
oms_terminate("m")
oms_delete("m")
