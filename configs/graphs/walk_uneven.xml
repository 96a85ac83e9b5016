<!-- The paper's complex task, blind: walk_impedance.xml for 16 steps over
     configs/scenes/uneven_course.xml (boxes of 1-5 cm tilted up to 15 degrees under both feet,
     some spanning two footprints; made by tools/uneven_course.py). Other courses:
     --set sim.scene=FILE; the QP-only baseline on the same course:
     wbc_host configs/graphs/walk_qp_only.xml --set planner.steps=16 --set sim.scene=configs/scenes/uneven_course.xml -->
<graph>
  <include file="walk_impedance.xml"/>
  <set name="planner.steps" value="16"/>
  <set name="sim.scene" value="configs/scenes/uneven_course.xml"/>
</graph>
