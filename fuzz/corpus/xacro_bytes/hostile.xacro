<robot name="h" xmlns:xacro="http://www.ros.org/wiki/xacro">
  <xacro:property name="a" value="${2**10}"/>
  <xacro:property name="b" value="${a * a if a > 3 else -a}"/>
  <xacro:property name="lazy" value="${b + 1}" lazy_eval="true"/>
  <xacro:macro name="self" params="n">
    <xacro:if value="${n > 0}"><link name="l${n}"/><xacro:self n="${n - 1}"/></xacro:if>
  </xacro:macro>
  <xacro:self n="5"/>
  <xacro:macro name="blk" params="*o **c"><joint name="j"><xacro:insert_block name="o"/><xacro:insert_block name="c"/></joint></xacro:macro>
  <xacro:blk><origin xyz="0 0 ${radians(90)}"/><c><axis xyz="0 0 1"/></c></xacro:blk>
  <xacro:element xacro:name="link"><xacro:attribute name="name" value="${'x' + str(int(1.5))}"/></xacro:element>
  <xacro:include filename="missing.xacro"/>
  <v x="$(optenv NOPE default)" y="${min(1, max(2, 3)) // 2 % 5}" z="${not (1 and 0) or 1}"/>
</robot>
