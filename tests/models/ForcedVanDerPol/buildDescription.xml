<?xml version="1.0" encoding="UTF-8"?>
<fmiBuildDescription fmiVersion="3.0">
  <BuildConfiguration modelIdentifier="ForcedVanDerPol" description="ForcedVanDerPol from C99 sources; the FMI 2.0 headers come from the importing tool">
    <SourceFileSet language="C99">
      <SourceFile name="fmi2_layer.c"/>
      <SourceFile name="instance.c"/>
      <SourceFile name="fmu_state.c"/>
      <SourceFile name="gf_common.c"/>
      <SourceFile name="model.c"/>
      <SourceFile name="integrator.c"/>
      <SourceFile name="forced_van_der_pol.c"/>
    </SourceFileSet>
    <Library name="m"/>
  </BuildConfiguration>
</fmiBuildDescription>
