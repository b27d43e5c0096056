#pragma once
// <SvgViewExporter>: pictures of a solved stage seen from the front and from the side, like
// the paper's figures: the shaded boundary surface, named curve regions drawn as lines (the
// sutures), a scale bar, and a title with the stage; "NOT CONVERGED" in red when so.
//
//   <SvgViewExporter state="@/suture/state" curves="suture_left suture_right"/>
//   writes suture_frontal.svg and suture_lateral.svg
#include "framework/core/Component.h"
#include "framework/stage/MechanicalState.h"

namespace sutura {

// How the skin is coloured: shaded, or by the largest principal stretch of each triangle.
enum class SvgColouring { None, Stretch };
SUTURA_ENUM_WORDS(SvgColouring, {SvgColouring::None, "none"}, {SvgColouring::Stretch, "stretch"})

class SvgViewExporter : public Component {
 public:
  RequiredLink<MechanicalState> stateLink{this, "state", "Solved stage to draw, e.g. @/gravity/state"};
  Data<std::string> file{this, "file", "{stage}_{view}.svg",
                         "File name in the output folder; {stage} and {view} are replaced", NonEmpty()};
  Data<std::vector<std::string>> views{
      this, "views", std::vector<std::string>{"frontal", "lateral"},
      "Views to draw: frontal (looking along -y, z up), lateral (looking along "
      "+x, z up)",
      NonEmpty()};
  Data<std::vector<std::string>> curves{
      this, "curves", std::vector<std::string>{},
      "Curve regions drawn as lines on top of the surface (empty: every curve "
      "region of the mesh)"};
  Data<SvgColouring> colourBy{
      this, "colourBy", SvgColouring::None,
      "Surface colouring: none (shaded skin colour) or stretch (largest principal stretch of "
      "each boundary triangle, with a legend)"};
  Data<int> width{this, "width", 640, "Picture width", "px", AtLeast(64)};
  Data<int> height{this, "height", 640, "Picture height", "px", AtLeast(64)};
  Data<double> pixelsPerMetre{
      this,
      "pixelsPerMetre",
      0.0,
      "Drawing scale (0: fit the picture); equal values give pictures comparable at the "
      "same scale",
      "px/m",
      NonNegative()};
  Data<std::string> title{this, "title", "", "Title above the picture (default: the stage and the view)"};

  void init() override;
  void run(RunContext& context) override;
};

}  // namespace sutura
