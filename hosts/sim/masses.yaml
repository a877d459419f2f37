# Masses of the simulated objects (docs/execution.md, "Objects"), by catalogue name
# (hosts/cli/eval/catalogue.yaml) or, for a YCB scan, by the folder of its mesh
# (meshes/ycb/<folder>/textured.obj). `mass` in kg; or `density` in kg/m^3, multiplied by the
# volume of the object's solid parts (a shell's wall only). An object found in neither takes
# 500 kg/m^3 times its volume.
#
# YCB: the published object list of the YCB set (Calli et al., "The YCB object and model set";
# ycbbenchmarks.com, object-list-Sheet1.pdf), masses in g.
# Analytic objects: "approx." values are typical retail figures divided by the catalogue's
# volume (a full container's effective density), or the density of the material of a shell.
objects:
  tennis_ball:     {mass: 0.058, source: "YCB 056, 58 g"}
  softball:        {mass: 0.191, source: "YCB 054, 191 g"}
  baseball:        {mass: 0.138, source: "YCB 055, 138 g"}
  orange:          {mass: 0.047, source: "YCB 017, 47 g"}
  master_chef_can: {mass: 0.414, source: "YCB 002, 414 g"}
  tomato_soup_can: {mass: 0.349, source: "YCB 005, 349 g"}
  mug:             {mass: 0.118, source: "YCB 025, 118 g"}
  mustard_bottle:  {mass: 0.603, source: "YCB 006, 603 g"}
  bowl:            {mass: 0.147, source: "YCB 024, 147 g"}
  cracker_box:     {mass: 0.411, source: "YCB 003, 411 g"}
  sugar_box:       {mass: 0.514, source: "YCB 004, 514 g"}
  gelatin_box:     {mass: 0.097, source: "YCB 009, 97 g"}
  wood_block:      {mass: 0.729, source: "YCB 036, 729 g"}
  banana:          {mass: 0.066, source: "YCB 011, 66 g"}
  billiard_ball:   {mass: 0.163, source: "WPA equipment specification, 156-170 g"}
  golf_ball:       {mass: 0.0459, source: "Rules of Golf, at most 45.93 g"}
  apple:           {density: 850, source: "apple flesh, approx. 850 kg/m^3 (apples float)"}
  grapefruit:      {density: 900, source: "citrus, approx. 900 kg/m^3"}
  plum_ellipsoid:  {density: 1000, source: "stone fruit, approx. 1000 kg/m^3"}
  can_330ml:       {density: 880, source: "full 330 ml can approx. 345 g over its 393 cm^3"}
  can_500ml:       {density: 900, source: "full 500 ml can approx. 515 g over its 575 cm^3"}
  soup_can_300:    {density: 780, source: "full No. 300 can approx. 400 g over its 512 cm^3"}
  tuna_can:        {density: 750, source: "tuna can approx. 170 g (YCB 007: 171 g) over 227 cm^3"}
  chips_tube:      {density: 200, source: "chips tube approx. 205 g (YCB 001) over 1016 cm^3"}
  water_bottle:    {density: 760, source: "full 500 ml bottle approx. 520 g over its 680 cm^3"}
  drinking_glass:  {density: 2500, source: "soda-lime glass, 2500 kg/m^3 (the wall)"}
  tall_glass:      {density: 2500, source: "soda-lime glass, 2500 kg/m^3 (the wall)"}
  paper_cup:       {density: 700, source: "paperboard, approx. 700 kg/m^3 (the wall)"}
  mug_closed:      {density: 730, source: "mug with lid approx. 350 g over its 477 cm^3"}
  mug_open:        {density: 2400, source: "stoneware, approx. 2400 kg/m^3 (the wall)"}
  travel_mug:      {density: 400, source: "empty travel mug approx. 350 g over its 880 cm^3"}
  travel_mug_handle: {density: 400, source: "empty travel mug approx. 360 g over its 908 cm^3"}
  cereal_bowl:     {density: 2400, source: "stoneware, approx. 2400 kg/m^3 (the shell)"}
  duct_tape:       {density: 1100, source: "tape roll approx. 260 g over its 238 cm^3"}
  cereal_box:      {density: 135, source: "cereal box approx. 500 g over its 3724 cm^3"}
  cookie_box:      {density: 340, source: "cookie box approx. 300 g over its 880 cm^3"}
  soap_box:        {density: 550, source: "bar soap box approx. 120 g over its 216 cm^3"}
  foil_box:        {density: 500, source: "foil roll box approx. 390 g over its 775 cm^3"}
  chocolate_bar:   {density: 650, source: "100 g bar over its 154 cm^3"}
  toothpaste_box:  {density: 340, source: "75 ml toothpaste box approx. 110 g over its 325 cm^3"}
  tissue_box:      {density: 100, source: "tissue box approx. 260 g over its 2592 cm^3"}
  milk_carton:     {density: 870, source: "full 1 l carton approx. 1030 g over its 1186 cm^3"}
