// The pre-operative breast of the asymmetric case (paper §6.3, scenes/reduction_asymmetric.xml)
// as a Gmsh mesh with the region names of <BreastGeometry> (docs/model.md): frontal wedge
// alphaL = 15 deg, alphaR = 45 deg, the base released over 30 deg next to each cut face. The
// geometry and regions are those of the Gmsh mesh family (tools/study/geometries/breast_body.geo).
// Element size: lc (m), and lcLeft for x > 0 (the side of the left cut face); unequal sizes give
// truly non-matching halves (different node counts on the two cut faces and suture lines):
//   gmsh -3 -format msh41 -setnumber lc 0.016 -setnumber lcLeft 0.008 breast_asymmetric.geo \
//     -o breast_asymmetric_nonmatching.msh
aLdeg = 15; aRdeg = 45; betaDeg = 30;
If (!Exists(lc))
  lc = 0.016;
EndIf
If (!Exists(lcLeft))
  lcLeft = lc;
EndIf
h = lc;
Include "../../../tools/study/geometries/breast_body.geo";
If (lcLeft != lc)
  Field[1] = Box;
  Field[1].XMin = 0; Field[1].XMax = 1; Field[1].YMin = -1; Field[1].YMax = 1;
  Field[1].ZMin = -1; Field[1].ZMax = 1;
  Field[1].VIn = lcLeft; Field[1].VOut = lc;
  Background Field = 1;
  Mesh.CharacteristicLengthFromPoints = 0;
  Mesh.CharacteristicLengthExtendFromBoundary = 0;
  Mesh.CharacteristicLengthMin = 0.625 * (lc < lcLeft ? lc : lcLeft);
  Mesh.CharacteristicLengthMax = (lc > lcLeft ? lc : lcLeft);
EndIf
