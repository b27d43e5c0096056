<?xml version="1.0"?>
<!--
  Breast reduction, the paper's symmetric case (§6.2) on a Gmsh mesh whose two halves do not
  match: tests/data/meshes/breast_nonmatching.msh (from breast_symmetric.geo with lc = 12 mm and
  lcLeft = 6 mm on the x > 0 side, Gmsh 4.8): the left cut face has 320 triangles, the right one
  101; the suture lines 21 and 11 edges. The paper's headline, suturing "between two interfaces
  with non-matching meshes", with nothing in common between the faces but the geometry.
  Everything else is reduction_symmetric_gmsh.xml. On this mesh the one-step closing guess
  inverts elements, so the suture stage closes by continuation (WedgeClosingGuess closingSteps,
  automatic: docs/model.md, "First guess").

  Coordinates (docs/notation.md §1): x lateral, y anterior (out of the chest), z up; trunk plane y = 0.
  Angles phi around the y axis are measured from -z, positive towards -x (the right of the
  frontal picture); the right cut face lies at phi = +alphaR, the left one at phi = -alphaL.
-->
<Scene>
  <!-- Same breast as reduction_symmetric.xml (R = 9 cm, d = 2 cm, wedge 30/30 deg, the base
       released over 30 deg next to each cut face), meshed by Gmsh twice as fine on x > 0
       (unstructured, 2595 nodes, 11510 tetrahedra, in metres). -->
  <GmshLoader name="breast" file="../tests/data/meshes/breast_nonmatching.msh"/>

  <Node name="suture">
    <!-- Breast fat + gland: E = 3.0 kPa (in vivo aspiration, 7 volunteers, Payan group; docs/materials.md);
         nu = 0.45 is an assumption (nearly incompressible soft tissue), giving mu = 1034 Pa, lambda = 9310 Pa. -->
    <NeoHookean name="tissue" mesh="@/breast" youngModulus="3000" poissonRatio="0.45"/>
    <!-- Skin: E = 56 kPa (in vivo aspiration), thickness 1.55 mm (in vivo suction study), nu = 0.5
         (assumption); plane-stress membrane moduli mu_s = 28.9 N/m, lambda_s = 57.9 N/m. -->
    <SkinMembrane name="skin" mesh="@/breast" region="skin" youngModulus="56e3" thickness="1.55e-3" poissonRatio="0.5"/>

    <!-- Back Gamma_B fixed to the chest (paper eq. 2). -->
    <FixedConstraint name="back" mesh="@/breast" region="back" priority="0"/>
    <!-- Trunk plane y = 0 on the whole base Gamma_C (agrees with the fixed back; it is what keeps
         the cut faces' base lines on the chest where the back loses, see below). -->
    <PlaneConstraint name="trunk" mesh="@/breast" region="chassaignac" point="0 0 0" normal="0 1 0" priority="1"/>
    <!-- The released base sectors slide against the retro-mammary (Chassaignac) layer, as in the
         gravity stage (c = 500 Pa; on the fixed back it does nothing). -->
    <ChassaignacLayer name="chassaignac" mesh="@/breast" region="chassaignac" coefficient="500"/>
    <!-- Both cut faces pressed onto the suture plane Pi_theta: x = tan(theta) z (paper eq. 4).
         AMBIGUOUS IN THE PAPER: where the back meets a cut face (the faces' base lines) the nodes
         cannot be both fixed and on Pi_theta. Our choice: the cut-face plane wins (priority 1 >
         back's 0), and with the trunk plane those nodes slide on the line Pi_theta ∩ {y = 0};
         the base next to each cut face is released (the mesh's rearLeft/rearRight sectors, 30 deg,
         are not part of "back"), so those nodes slide beside sliding neighbours. -->
    <PlaneConstraint name="suturePlane" mesh="@/breast" region="cutFaces" angle="0" priority="1"/>
    <!-- Knitting (paper eq. 5, §6.1): each node of gamma_R follows the point of gamma_L at the same
         relative arc length from the apex A. -->
    <KnittingConstraint name="knitting" mesh="@/breast" slave="sutureRight" master="sutureLeft" startRegion="apex"/>

    <!-- First guess: the wedge closed by a smooth turn around the y axis (docs/model.md, "First guess"), fading
         in above the chest so the back stays in place; it follows the suture plane's angle. -->
    <WedgeClosingGuess name="closing" alphaL="30" alphaR="30" theta="@suturePlane.angle"/>
    <MechanicalState name="state" mesh="@/breast" initialGuess="@closing"/>
    <!-- Newton (KINSOL), strategy "energy": steps shortened until the energy decreases (KINSOL's own
         line search works on |grad E|^2 and stalls on the suture at finer meshes,
         docs/studies/convergence_default_solver.md). Where the Hessian is not positive definite (the
         closing's first iterations) the element-projected Hessian instead of a diagonal shift
         (hessian="fallback"); with the local relaxation where the residual then sits, 5-7 Newton
         iterations at 90k-113k tetrahedra instead of 10-17 (docs/studies/speed.md, "Suture stage"). -->
    <KinsolSolver name="solver" hessian="fallback"/>
  </Node>

  <!-- Gravity (paper §4-5). The sutured shape is the new stress-free reference (the paper drops
       the suture stresses). -->
  <Node name="gravity">
    <NeoHookean name="tissue" mesh="@/breast" youngModulus="3000" poissonRatio="0.45"/>
    <SkinMembrane name="skin" mesh="@/breast" region="skin" youngModulus="56e3" thickness="1.55e-3" poissonRatio="0.5"/>
    <!-- Density 1000 kg/m^3: upper end of 940-1000 kg/m^3 (mammaplasty specimens; docs/materials.md).
         Standing patient; supine: acceleration="0 -9.81 0", prone: "0 9.81 0". -->
    <Gravity name="gravity" mesh="@/breast" density="1000" acceleration="0 0 -9.81"/>
    <!-- Chassaignac (retro-mammary) layer J4 on Gamma_C. No published coefficient exists
         (docs/materials.md); 500 Pa is the weight per area of a 5 cm column of tissue (1000 * 9.81 * 0.05). -->
    <ChassaignacLayer name="chassaignac" mesh="@/breast" region="chassaignac" coefficient="500"/>

    <!-- The fold gamma_D (the whole rim where skin meets chest) is fixed: highest priority. -->
    <FixedConstraint name="fold" mesh="@/breast" region="fold" priority="3"/>
    <!-- Gamma_C slides on the trunk plane. -->
    <PlaneConstraint name="trunk" mesh="@/breast" region="chassaignac" point="0 0 0" normal="0 1 0" priority="0"/>
    <!-- Stick: the sutured faces stay together. A node of gamma_R keeps its place on an edge of
         gamma_L (priority 2), the other nodes of Gamma_R on a triangle of Gamma_L (priority 1). -->
    <StickConstraint name="stickLines" mesh="@/breast" slave="sutureRight" master="sutureLeft" priority="2"/>
    <StickConstraint name="stickFaces" mesh="@/breast" slave="cutRight" master="cutLeft" priority="1"/>

    <MechanicalState name="state" mesh="@/breast" rest="@/suture/state"/>
    <!-- Trust-region Newton (strategy "trustregion"): the compressed skin of the gravity stage
         makes the Hessian indefinite at the solution; the trust region follows that curvature
         instead of shifting it away and takes fewer iterations here than the default "energy"
         (8-9 against 10 at 113k tetrahedra, 16-22 against 23-28 on Gmsh meshes at 89k; it converges
         the 1M mesh, which "energy" does not: docs/studies/speed.md, "Trust region"). -->
    <KinsolSolver name="solver" strategy="trustregion"/>
  </Node>

  <!-- Results in the output folder: ParaView files (displacement, region tags, det F, energy
       density, skin stretch), frontal and lateral pictures at one common scale, metrics.json
       and the one-screen summary (apex = nipple A; suture lines' length and straightness). -->
  <VtuExporter name="sutureVtu" state="@/suture/state"/>
  <VtuExporter name="gravityVtu" state="@/gravity/state"/>
  <SvgViewExporter name="suturePictures" state="@/suture/state" curves="sutureLeft sutureRight fold" pixelsPerMetre="2400"/>
  <SvgViewExporter name="gravityPictures" state="@/gravity/state" curves="sutureLeft sutureRight fold" pixelsPerMetre="2400"/>
  <MetricsExporter name="metrics" apexRegion="apex" curves="sutureLeft sutureRight"/>
</Scene>
