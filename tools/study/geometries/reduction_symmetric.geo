// The geometry of scenes/reduction_symmetric.xml for the Gmsh mesh family (breast_body.geo):
// frontal wedge alphaL = 30 deg, alphaR = 30 deg, base released (rear sectors) over 30 deg
// next to each cut face.
aLdeg = 30; aRdeg = 30; betaDeg = 30;
Include "breast_body.geo";
