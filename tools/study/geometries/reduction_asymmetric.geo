// The geometry of scenes/reduction_asymmetric.xml for the Gmsh mesh family (breast_body.geo):
// frontal wedge alphaL = 15 deg, alphaR = 45 deg, base released (rear sectors) over 30 deg
// next to each cut face.
aLdeg = 15; aRdeg = 45; betaDeg = 30;
Include "breast_body.geo";
