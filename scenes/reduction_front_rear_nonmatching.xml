<?xml version="1.0"?>
<!--
  Breast reduction, the paper's front and rear case (§6.4) on a generated mesh whose two halves
  do not match: the left half (phi > 180 deg, the left cut face's side) is meshed twice as fine
  as the right one (BreastGeometry resolutionLeft = 12, resolution = 6), so the cut faces and
  suture lines have different node counts (suture lines 12 and 6 edges). Everything else is
  reduction_front_rear.xml. Symmetric frontal wedge
  alphaL = alphaR = 30 deg, suture plane theta = 0, and a rear incision.

  THE REAR CUT IS OUR CHOICE (the paper gives no geometry): next to each cut face, the base is
  cut free from the chest (a slit in the trunk plane, zero thickness) over 30 deg of phi, from
  the rim inward to the axis: regions rearRight (phi in [30, 60] deg) and rearLeft (phi in
  [-60, -30] deg), the paper's Gamma_BR and Gamma_BL. They are not fixed but sutured onto the
  trunk plane (f_y = 0, sliding; paper eq. 3), so the wedge can also close at the chest. The
  back Gamma_B is the rest of the base. Picture: docs/model.md.
  Stage 1 sutures the cut faces, stage 2 lets the sutured breast hang in gravity (standing
  patient). The model and every choice: docs/model.md.

  Coordinates (docs/notation.md §1): x lateral, y anterior (out of the chest), z up; trunk plane y = 0.
  Angles phi around the y axis are measured from -z, positive towards -x (the right of the
  frontal picture); the right cut face lies at phi = +alphaR, the left one at phi = -alphaL.
-->
<Scene>
  <!-- Pre-operative breast: sphere R = 9 cm centred 2 cm behind the trunk plane, 1026 mL before
       incision (macromastia ~1000 mL, MRI n = 400; docs/materials.md). Right half at resolution 6,
       left half at 12, each with its own automatic angular layers (angularLayers must then be
       automatic), joined by one transition layer at phi = 180 deg (docs/model.md, "Truly
       non-matching halves"). The problem is mirror-symmetric, the mesh is not. -->
  <BreastGeometry name="breast" radius="0.09" truncation="0.02" alphaL="30" alphaR="30" resolution="6"
                  resolutionLeft="12" rearAngleLeft="30" rearAngleRight="30" rearInnerRadius="0"/>

  <Node name="suture">
    <!-- Breast fat + gland: E = 3.0 kPa (in vivo aspiration, 7 volunteers, Payan group; docs/materials.md);
         nu = 0.45 is an assumption (nearly incompressible soft tissue), giving mu = 1034 Pa, lambda = 9310 Pa. -->
    <NeoHookean name="tissue" mesh="@/breast" youngModulus="3000" poissonRatio="0.45"/>
    <!-- Skin: E = 56 kPa (in vivo aspiration), thickness 1.55 mm (in vivo suction study), nu = 0.5
         (assumption); plane-stress membrane moduli mu_s = 28.9 N/m, lambda_s = 57.9 N/m. -->
    <SkinMembrane name="skin" mesh="@/breast" region="skin" youngModulus="56e3" thickness="1.55e-3" poissonRatio="0.5"/>

    <!-- Back Gamma_B (the base minus the rear faces) fixed to the chest (paper eq. 2). -->
    <FixedConstraint name="back" mesh="@/breast" region="back" priority="0"/>
    <!-- Trunk plane y = 0 on the whole base Gamma_C = back + rearLeft + rearRight: for the rear
         faces it is the paper's suture onto the trunk (eq. 3), sliding. -->
    <PlaneConstraint name="trunk" mesh="@/breast" region="chassaignac" point="0 0 0" normal="0 1 0" priority="1"/>
    <!-- Both cut faces pressed onto the suture plane Pi_theta: x = tan(theta) z (paper eq. 4).
         AMBIGUOUS IN THE PAPER: where the back meets a cut face (the faces' base lines) the nodes
         cannot be both fixed and on Pi_theta. Our choice: the cut-face plane wins (priority 1 >
         back's 0), and with the trunk plane those nodes slide on the line Pi_theta ∩ {y = 0}.
         For the other choice (back wins: the wedge stays open at the chest), give the back
         priority 2. -->
    <PlaneConstraint name="suturePlane" mesh="@/breast" region="cutFaces" angle="0" priority="1"/>
    <!-- Knitting (paper eq. 5, §6.1): each node of gamma_R follows the point of gamma_L at the same
         relative arc length from the apex A. -->
    <KnittingConstraint name="knitting" mesh="@/breast" slave="sutureRight" master="sutureLeft" startRegion="apex"/>
    <!-- Not in the paper: the rear lines (cut face ∩ rear face, on the chest) could be knitted too,
         <KnittingConstraint name="rearKnitting" mesh="@/breast" slave="rearLineRight"
                             master="rearLineLeft" start="0 0 0"/>
         Without it both lines slide on the same line Pi_theta ∩ {y = 0} without being joined. -->

    <!-- First guess: the wedge closed by a smooth turn around the y axis (docs/model.md, "First guess"), fading
         in above the chest so the back stays in place; it follows the suture plane's angle. -->
    <WedgeClosingGuess name="closing" alphaL="@/breast.alphaL" alphaR="@/breast.alphaR" theta="@suturePlane.angle"/>
    <!-- (the rear faces rearLeft/rearRight turn with the closing, fading out across their sectors) -->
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
  <SvgViewExporter name="suturePictures" state="@/suture/state" curves="sutureLeft sutureRight fold rearLineLeft rearLineRight" pixelsPerMetre="2400"/>
  <SvgViewExporter name="gravityPictures" state="@/gravity/state" curves="sutureLeft sutureRight fold rearLineLeft rearLineRight" pixelsPerMetre="2400"/>
  <MetricsExporter name="metrics" apexRegion="apex" curves="sutureLeft sutureRight"/>
</Scene>
