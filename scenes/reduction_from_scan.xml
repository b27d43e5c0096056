<?xml version="1.0"?>
<!--
  Breast reduction on a scanned breast: the paper's symmetric case (reduction_symmetric.xml,
  §6.2) with <BreastGeometry> replaced by <ScannedBreast> (components/scan/ScannedBreast.h,
  docs/model.md "Scan workflow"). Stage 1 sutures the cut faces, stage 2 lets the sutured
  breast hang in gravity (standing patient). Every other element is that scene's.

  Coordinates (docs/notation.md §1): x lateral, y anterior (out of the chest), z up; trunk plane y = 0.
-->
<Scene>
  <!-- Pre-operative breast from a 3-D surface scan instead of the sphere: a synthetic ptotic
       (sagging, elongated) breast with scanner-like noise, uneven triangles and a ragged
       boundary, in a scanner's own frame and in mm (tests/data/scans/ptotic.ply, made by
       tools/make-test-scans; its frame marks are in ptotic.txt). The marks place the model
       frame of docs/model.md: the nipple, a point and the outward normal of the chest wall,
       and the patient's up. The same incisions as reduction_symmetric.xml: wedge 30/30 deg,
       base released next to each cut face over 30 deg. -->
  <ScannedBreast name="breast" file="../tests/data/scans/ptotic.ply" scale="0.001"
                 nipple="88.5575 35.7867 879.7826" chestPoint="120.0000 -40.0000 900.0000"
                 chestNormal="-0.4912 0.8653 0.1000" up="-0.2454 -0.2476 0.9373"
                 alphaL="30" alphaR="30" resolution="6"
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
    <KinsolSolver name="solver" strategy="energy" hessian="fallback"/>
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
    <!-- Newton (KINSOL) with steps shortened until the energy decreases, and a diagonal shift
         where the Hessian is indefinite: KINSOL's own line search works on |grad E|^2 and
         stalls on the suture at finer meshes (docs/studies/convergence_default_solver.md). -->
    <KinsolSolver name="solver" strategy="energy"/>
  </Node>

  <!-- Results in the output folder: ParaView files (displacement, region tags, det F, energy
       density, skin stretch), frontal and lateral pictures at one common scale, metrics.json
       and the one-screen summary (apex = nipple A; suture lines' length and straightness). -->
  <VtuExporter name="sutureVtu" state="@/suture/state"/>
  <VtuExporter name="gravityVtu" state="@/gravity/state"/>
  <SvgViewExporter name="suturePictures" state="@/suture/state" curves="sutureLeft sutureRight fold" pixelsPerMetre="2400"/>
  <SvgViewExporter name="gravityPictures" state="@/gravity/state" curves="sutureLeft sutureRight fold" pixelsPerMetre="2400"/>
  <MetricsExporter name="metrics" apexRegion="apex" curves="sutureLeft sutureRight"/>
  <!-- The predicted skin after each stage in the scan's own frame and unit (mm), to open over
       the scan, as STL, PLY (with each vertex's signed distance to the scan, mm) and OBJ:
       breast_skin_scan.* (before surgery), suture_skin_scan.*, gravity_skin_scan.*. -->
  <ScanSurfaceExporter name="sutureScan" state="@/suture/state" scan="@/breast" format="stl ply obj"/>
  <ScanSurfaceExporter name="gravityScan" state="@/gravity/state" scan="@/breast" format="stl ply obj"/>
</Scene>
