-- Which tolerance SpurGearPair's integrator uses inside OMSimulator (README, "Solver tolerance").
-- By hand, where OMSimulator is built (../shared/tools/build_fmi_tools.sh builds it):
--   gearfmu build SpurGearPair -o .   # SpurGearPair.fmu into this folder
--   OMSimulator omsimulator_tolerance.lua
-- prints rtol after initialization for the three cases: the user's rtol with the master's tolerance, the
-- master's tolerance alone, and OMSimulator's default (1e-4) alone.
local function case(label, user_rtol, master_tol)
  oms_setTempDirectory("./tmp")
  oms_newModel("m")
  oms_addSystem("m.root", oms_system_wc)
  oms_addSubModel("m.root.gear", "SpurGearPair.fmu")
  oms_setResultFile("m", "")
  oms_setStopTime("m", 0.001)
  oms_setFixedStepSize("m.root", 1e-4)
  if master_tol then oms_setTolerance("m.root", master_tol) end
  if user_rtol then oms_setReal("m.root.gear.rtol", user_rtol) end
  oms_instantiate("m")
  oms_initialize("m")
  local v = oms_getReal("m.root.gear.rtol")
  print(label .. ": rtol = " .. v)
  oms_terminate("m")
  oms_delete("m")
end
case("user rtol 1e-9, master tolerance 1e-6", 1e-9, 1e-6)
case("master tolerance 1e-6 alone", nil, 1e-6)
case("OMSimulator's default tolerance alone", nil, nil)
