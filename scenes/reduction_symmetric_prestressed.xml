<?xml version="1.0"?>
<!--
  Breast reduction, symmetric case (alphaL = alphaR = 30 deg, theta = 0, no rear incision, base released next to the cuts), with a
  gravity stage that KEEPS THE SUTURE'S STRESSES. This goes beyond the paper: the paper's
  gravity stage (reduction_symmetric.xml) takes the sutured shape as a new stress-free
  reference and drops the suture stresses. Here the gravity stage is the suture problem
  itself (same rest shape = the incised mesh, same fixed back, released sectors, suture plane
  and knitting) with gravity added, started from the solved suture state.
  The model and every choice: docs/model.md, "Beyond the paper".

  Coordinates (docs/notation.md §1): x lateral, y anterior (out of the chest), z up; trunk plane y = 0.
  Angles phi around the y axis are measured from -z, positive towards -x (the right of the
  frontal picture); the right cut face lies at phi = +alphaR, the left one at phi = -alphaL.
-->
<Scene>
  <!-- Pre-operative breast: sphere R = 9 cm centred 2 cm behind the trunk plane, 1026 mL before
       incision (macromastia ~1000 mL, MRI n = 400; docs/materials.md). resolution 6 gives 1520
       tetrahedra (the paper used 1246). Matching left/right meshes here (perturbation 0), so
       the symmetric result can be checked for symmetry. -->
  <!-- The base is RELEASED next to each cut face over 30 deg (BreastGeometry's rear sectors from
       the rim to the axis: removed from the fixed back, they slide on the trunk plane, held by
       the Chassaignac layer below). Our choice where the paper is silent: with the back fixed
       right up to the cut faces (eq. 2 literally; rearAngleLeft = rearAngleRight = 0) the base
       lines jump onto Pi_theta next to fixed nodes, and the suture energy grows without bound
       under refinement (docs/studies/corner.md, docs/model.md). -->
  <BreastGeometry name="breast" radius="0.09" truncation="0.02" alphaL="30" alphaR="30" resolution="6"
                  rearAngleLeft="30" rearAngleRight="30" rearInnerRadius="0"/>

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
         the base next to each cut face is released (BreastGeometry rearAngle*, see above), so
         those nodes slide beside sliding neighbours. -->
    <PlaneConstraint name="suturePlane" mesh="@/breast" region="cutFaces" angle="0" priority="1"/>
    <!-- Knitting (paper eq. 5, §6.1): each node of gamma_R follows the point of gamma_L at the same
         relative arc length from the apex A. -->
    <KnittingConstraint name="knitting" mesh="@/breast" slave="sutureRight" master="sutureLeft" startRegion="apex"/>

    <!-- First guess: the wedge closed by a smooth turn around the y axis (docs/model.md, "First guess"), fading
         in above the chest so the back stays in place; it follows the suture plane's angle. -->
    <WedgeClosingGuess name="closing" alphaL="@/breast.alphaL" alphaR="@/breast.alphaR" theta="@suturePlane.angle"/>
    <MechanicalState name="state" mesh="@/breast" initialGuess="@closing"/>
    <!-- Newton (KINSOL), strategy "energy": steps shortened until the energy decreases (KINSOL's own
         line search works on |grad E|^2 and stalls on the suture at finer meshes,
         docs/studies/convergence_default_solver.md). Where the Hessian is not positive definite (the
         closing's first iterations) the element-projected Hessian instead of a diagonal shift
         (hessian="fallback"); with the local relaxation where the residual then sits, 5-7 Newton
         iterations at 90k-113k tetrahedra instead of 10-17 (docs/studies/speed.md, "Suture stage"). -->
    <KinsolSolver name="solver" hessian="fallback"/>
  </Node>

  <!-- Gravity with the suture's stresses kept. Rest shape: the incised mesh (no rest link), so
       the tissue and skin still carry the stresses of closing the wedge. Starts from the solved
       suture state (already on the suture plane, knitted, no inverted element).
       Constraint set (our choice, docs/model.md "Beyond the paper"): the suture stage's own, so
       that without load this stage is the suture equilibrium (a test checks it):
         - back Gamma_B fixed (priority 0), the released sectors next to the cut faces sliding on
           the trunk plane, held by the Chassaignac layer (measured from the incised mesh). Fixing
           the fold instead (the paper's gravity stage) would pull the rim nodes of the released
           sectors back to their open, incised positions (24 mm);
         - cut faces on the suture plane Pi_theta and knitting of gamma_R onto gamma_L, as in the
           suture stage. They replace the paper's stick conditions, which need a reference in
           which the faces touch. With theta = 0 and a symmetric case under standing, supine or
           prone gravity, x = 0 is a plane of symmetry, so keeping the faces on it restricts
           nothing that the symmetric solution does not already satisfy. -->
  <Node name="gravity">
    <NeoHookean name="tissue" mesh="@/breast" youngModulus="3000" poissonRatio="0.45"/>
    <SkinMembrane name="skin" mesh="@/breast" region="skin" youngModulus="56e3" thickness="1.55e-3" poissonRatio="0.5"/>
    <!-- Density 1000 kg/m^3: upper end of 940-1000 kg/m^3 (mammaplasty specimens; docs/materials.md).
         Standing patient; supine: acceleration="0 -9.81 0", prone: "0 9.81 0". -->
    <Gravity name="gravity" mesh="@/breast" density="1000" acceleration="0 0 -9.81"/>
    <!-- Chassaignac (retro-mammary) layer J4 on Gamma_C, c = 500 Pa as in reduction_symmetric.xml
         (no published value; weight per area of a 5 cm tissue column). -->
    <ChassaignacLayer name="chassaignac" mesh="@/breast" region="chassaignac" coefficient="500"/>

    <FixedConstraint name="back" mesh="@/breast" region="back" priority="0"/>
    <PlaneConstraint name="trunk" mesh="@/breast" region="chassaignac" point="0 0 0" normal="0 1 0" priority="1"/>
    <PlaneConstraint name="suturePlane" mesh="@/breast" region="cutFaces" angle="@/suture/suturePlane.angle" priority="1"/>
    <KnittingConstraint name="knitting" mesh="@/breast" slave="sutureRight" master="sutureLeft" startRegion="apex"/>

    <MechanicalState name="state" mesh="@/breast" initialGuess="@/suture/state"/>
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
